//! Golden values: the shipped `sweeps/paper.toml` and a small `place` study give the same run
//! ids and the same values, bit for bit, as the build they were stored from. A change that is
//! meant to move results (a new default, a new wind variant) updates the tables below in the
//! same commit and says why in CHANGELOG.md; on a mismatch this test prints the whole table as
//! it is now, ready to paste.
//!
//! Each row: run id, status, then `amplitude_m`, `amplitude_max_m`, `frequency_hz` and
//! `bending_strain_pp` as Rust's shortest round-trip form of the f64 (a literal that parses to
//! the same bits), `steps`, and the first 16 hex digits of the SHA-256 of the run's
//! `outcome_json` (every outcome field but the timings, so any changed bit anywhere shows).

use aeolian_engine::read_runs;
use serde_json::{Map, Value};
use sha2::{Digest, Sha256};
use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_aeolian");

/// A row of the golden table.
type Golden = (
    &'static str,
    &'static str,
    [Option<f64>; 4],
    i64,
    &'static str,
);

/// `sweeps/paper.toml`, re-stored when the steady test came to watch the clamp (CHANGELOG, 2026-12-25).
const PAPER: &[Golden] = &[
    (
        "3cd0dbabbe527132",
        "ok",
        [
            Some(0.00020048123297246122),
            Some(0.0002571213832284389),
            Some(15.792410117429435),
            Some(3.469792411156824e-6),
        ],
        770220,
        "589ea6c9bbb72863",
    ),
    (
        "3de57db21e7250f6",
        "ok",
        [
            Some(0.015933274123692016),
            Some(0.03187169330677619),
            Some(21.516808760547526),
            Some(0.0035464798691284007),
        ],
        25000000,
        "ff9332ac220dab16",
    ),
    (
        "53063bcd8f5b6af4",
        "ok",
        [
            Some(0.00022287245318742974),
            Some(0.00027197816577546007),
            Some(16.06329768813),
            Some(4.986949271486778e-6),
        ],
        462132,
        "d8c1e34e3d2de307",
    ),
    (
        "55b9398b544a1d8b",
        "ok",
        [
            Some(0.018711724921985248),
            Some(0.042385189463712655),
            Some(20.820965758553314),
            Some(0.004315264869166892),
        ],
        25000000,
        "01fbe7fe5c8e9251",
    ),
    (
        "aac1e92d9cecc502",
        "ok",
        [
            Some(0.01534507757394862),
            Some(0.03544878139390537),
            Some(27.611671960050835),
            Some(0.005151874198188952),
        ],
        25000000,
        "f6b74ff5d8673252",
    ),
    (
        "d386d5f84dde8481",
        "ok",
        [
            Some(0.020826875303877564),
            Some(0.0415536765505046),
            Some(15.046045776650457),
            Some(0.0034399982142337246),
        ],
        25000000,
        "8a0de0611beacc55",
    ),
    (
        "e67adf651a1a192f",
        "ok",
        [
            Some(0.012492215731949518),
            Some(0.027245413738796697),
            Some(31.899757943631457),
            Some(0.004114187473262355),
        ],
        25000000,
        "2cd3cc038dda8286",
    ),
    (
        "ec9102b12b93e186",
        "ok",
        [
            Some(0.0001361601884072399),
            Some(0.00016453506975386517),
            Some(15.878660041832756),
            Some(8.818294539040543e-6),
        ],
        256740,
        "9640eeed3c6171f3",
    ),
    (
        "fb9fef55fd8caa72",
        "ok",
        [
            Some(1.5532962454843507e-5),
            Some(1.8197215706795757e-5),
            Some(15.869750661448169),
            Some(1.9721451748027944e-6),
        ],
        616176,
        "7126bd0cb09201c0",
    ),
    (
        "ff2a24f63afd102d",
        "ok",
        [
            Some(0.012190042161846694),
            Some(0.02795356078079695),
            Some(36.90132107297015),
            Some(0.015116248248465816),
        ],
        25000000,
        "bd512111064e6f7d",
    ),
];

/// The light-damper study of tests/place_cli.rs (two winds), re-stored with the table above.
const PLACE: &[Golden] = &[
    (
        "0c0909b0e8889912",
        "ok",
        [
            Some(0.0070766864682258864),
            Some(0.007228908042916776),
            Some(15.648731182221649),
            Some(0.0006183622336874903),
        ],
        318857,
        "75e01c1224471433",
    ),
    (
        "0de0ad5440724ad0",
        "ok",
        [
            Some(0.008420578507703143),
            Some(0.008690512274787503),
            Some(15.681355733903587),
            Some(0.0006674269781514728),
        ],
        331485,
        "dc3ab886a98b5dcb",
    ),
    (
        "2a3362ce0cdddb6f",
        "ok",
        [
            Some(0.007240019579404071),
            Some(0.007371785396203414),
            Some(15.652708932235143),
            Some(0.0006242333666569979),
        ],
        328328,
        "a9c392b9bfa88348",
    ),
    (
        "352842dc191f3099",
        "ok",
        [
            Some(0.0078090783926042595),
            Some(0.007908439983481345),
            Some(15.671477826187395),
            Some(0.000687607187887388),
        ],
        325171,
        "e2a4569d183ff2b0",
    ),
    (
        "38092bf7df9e8a87",
        "ok",
        [
            Some(0.010675644769162149),
            Some(0.010879918736896935),
            Some(15.770350394475791),
            Some(0.0009977256986166934),
        ],
        233618,
        "c20d244a40536fec",
    ),
    (
        "47326bc5f7962fc4",
        "ok",
        [
            Some(0.007752802227586152),
            Some(0.007987470126750322),
            Some(15.666453566399245),
            Some(0.0006613235072408655),
        ],
        284130,
        "5f67658946d92e6d",
    ),
    (
        "b60dd26ed63b6d06",
        "ok",
        [
            Some(0.007117507284249729),
            Some(0.007323732496538719),
            Some(15.650402747797116),
            Some(0.0006243424069566313),
        ],
        268345,
        "ce3a0effcabc1e50",
    ),
    (
        "c00e038f4181cd54",
        "ok",
        [
            Some(0.007174544906180821),
            Some(0.007432167652627076),
            Some(15.651797101834024),
            Some(0.0006302403138236184),
        ],
        280973,
        "7c69815346b1ede4",
    ),
    (
        "e7747ffff25d1b3a",
        "ok",
        [
            Some(0.0071867692080834975),
            Some(0.007411701026112754),
            Some(15.653025517929894),
            Some(0.0006322108593012834),
        ],
        265188,
        "1f2c67540c427334",
    ),
    (
        "f0f386e0e9a69f18",
        "ok",
        [
            Some(0.007627732090930335),
            Some(0.007829796251527143),
            Some(15.666850676879442),
            Some(0.0006765365744210298),
        ],
        268345,
        "d1e0862d7d318470",
    ),
    (
        "f4612f93872fc79c",
        "ok",
        [
            Some(0.007415701410537805),
            Some(0.007748528120293757),
            Some(15.657853387123652),
            Some(0.000646960782175176),
        ],
        220990,
        "38494374374f4b30",
    ),
];

/// `place`'s answer for that study: (candidate, position of the optimum in m, objective).
const PLACE_OPTIMUM: &[(&str, f64, f64)] = &[("custom ×1", 1.498, 0.0070766864682258864)];

/// The light-damper study of tests/place_cli.rs.
const STUDY: &str = "name = \"light\"\nobjective = \"max_amplitude\"\n[winds]\nspeed_mps = [2.0, 2.5]\n[[candidates]]\ntype = \"custom\"\nclamp_mass_kg = 0.1\nsides = [{ mass_kg = 0.3, inertia_kg_m2 = 1e-4, offset_m = 0.01, messenger_length_m = 0.12, messenger_ei_n_m2 = 4.9, loss_factor = 0.13 }]\nposition_m = { min = 0.5, max = 3.0 }\n[scene]\nconductor = { preset = \"LGJ-500/45-paper\" }\nspan = { length_m = 100.0, tension_pct_rts = 18.0 }\nmesh = { element_length_m = 0.5 }\ntime = { duration_s = 200.0, stop_when_steady = true }\nwind = { speed_mps = 2.0 }\nself_damping = { law = \"paper\", h_c = 1000.0 }\n";

const VALUES: [&str; 4] = [
    "amplitude_m",
    "amplitude_max_m",
    "frequency_hz",
    "bending_strain_pp",
];

/// A golden row as read from a dataset (owned strings).
type Row = (String, String, [Option<f64>; 4], i64, String);

/// One dataset row as a golden row.
fn golden_of(r: &Map<String, Value>) -> Row {
    let s = |k: &str| r.get(k).and_then(Value::as_str).unwrap_or("").to_string();
    let values = VALUES.map(|k| r.get(k).and_then(Value::as_f64));
    let outcome = s("outcome_json");
    let hash: String = Sha256::digest(outcome.as_bytes())
        .iter()
        .take(8)
        .map(|b| format!("{b:02x}"))
        .collect();
    (
        s("run_id"),
        s("status"),
        values,
        r.get("steps").and_then(Value::as_i64).unwrap_or(-1),
        hash,
    )
}

/// The table as Rust source, for pasting into this file.
fn as_source(rows: &[Row]) -> String {
    let mut t = String::from("&[\n");
    for (id, st, v, steps, h) in rows {
        let v: Vec<String> = v
            .iter()
            .map(|x| match x {
                Some(x) => format!("Some({x:?})"),
                None => "None".into(),
            })
            .collect();
        t += &format!(
            "    (\"{id}\", \"{st}\", [{}], {steps}, \"{h}\"),\n",
            v.join(", ")
        );
    }
    t + "]"
}

/// Compares a dataset's rows (sorted by run id) with `want`, bit for bit.
fn assert_golden(dir: &Path, want: &[Golden], what: &str) {
    let mut got: Vec<_> = read_runs(dir).unwrap().iter().map(golden_of).collect();
    got.sort_by(|a, b| a.0.cmp(&b.0));
    let same = got.len() == want.len()
        && got.iter().zip(want).all(|(g, w)| {
            g.0 == w.0
                && g.1 == w.1
                && g.2.iter().zip(&w.2).all(|(a, b)| match (a, b) {
                    (Some(a), Some(b)) => a.to_bits() == b.to_bits(),
                    (None, None) => true,
                    _ => false,
                })
                && g.3 == w.3
                && g.4 == w.4
        });
    assert!(
        same,
        "{what}: the dataset differs from the golden table; as it is now:\n{}",
        as_source(&got)
    );
}

fn aeolian(args: &[&str]) -> std::process::Output {
    let o = Command::new(BIN).args(args).output().unwrap();
    assert!(
        o.status.success() || o.status.code() == Some(3),
        "aeolian {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

#[test]
fn the_paper_sweep_gives_the_golden_run_ids_and_values() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let sweep = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/paper.toml");
    aeolian(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_golden(&out, PAPER, "sweeps/paper.toml");
}

#[test]
fn a_small_place_study_gives_the_golden_run_ids_values_and_optimum() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("light.toml");
    std::fs::write(&study, STUDY).unwrap();
    let out = dir.path().join("place");
    aeolian(&[
        "place",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_golden(&out, PLACE, "the light-damper study");
    let placement: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("placement.json")).unwrap())
            .unwrap();
    let got: Vec<(String, f64, f64)> = placement["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["label"].as_str().unwrap_or("").to_string(),
                c["positions_m"][0].as_f64().unwrap_or(f64::NAN),
                c["objective"].as_f64().unwrap_or(f64::NAN),
            )
        })
        .collect();
    let same = got.len() == PLACE_OPTIMUM.len()
        && got.iter().zip(PLACE_OPTIMUM).all(|(g, w)| {
            g.0 == w.0 && g.1.to_bits() == w.1.to_bits() && g.2.to_bits() == w.2.to_bits()
        });
    assert!(same, "placement.json's optima: now {got:?}");
}
