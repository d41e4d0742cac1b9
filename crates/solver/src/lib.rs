//! `aeolian-solver`: aeolian vibration of an overhead conductor by the finite particle method
//! (Xie et al. 2017; equations as corrected in `shared/docs/physics.md`). Pure physics: no files,
//! threads or progress bars.

/// `isa_dispatch!(isa, body::<generics>(args) : [G: Bound, ...] (arg: Type, ...) -> R)` calls the
/// `#[inline(always)]` function `body` compiled for the run-time instruction set `isa`
/// (AVX-512, AVX2 or the baseline): it defines the two `#[target_feature]` copies in place and
/// picks one. Every copy is the same code, so results are bit-identical (Rust never contracts
/// a·b + c into an FMA on its own).
macro_rules! isa_dispatch {
    ($isa:expr, $body:ident [$($g:ident : $b:path),*] ($($a:ident : $t:ty),*) -> $r:ty) => {{
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx512dq,avx2,avx")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn avx512<$($g: $b),*>($($a: $t),*) -> $r {
            $body($($a),*)
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,avx")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn avx2<$($g: $b),*>($($a: $t),*) -> $r {
            $body($($a),*)
        }
        match $isa {
            // SAFETY: an `Isa` other than Baseline only comes from `Isa::detect` or a checked
            // `Isa::available`: the CPU has its features.
            #[cfg(target_arch = "x86_64")]
            $crate::integrator::Isa::Avx512 => unsafe { avx512($($a),*) },
            #[cfg(target_arch = "x86_64")]
            $crate::integrator::Isa::Avx2 => unsafe { avx2($($a),*) },
            _ => $body($($a),*),
        }
    }};
}

pub mod chain3;
pub mod conductor;
pub mod coupling;
pub mod damper;
pub mod damper_spec;
pub mod damping;
pub mod ebm;
pub mod element;
pub mod fatigue;
pub mod integrator;
pub mod mesh;
pub mod probe;
pub mod reference;
pub mod relax;
pub mod scene;
pub mod simulate;
pub mod wind;

pub use scene::{Scene, SceneError};
pub use simulate::{simulate, simulate_with, Outcome, RunOptions, Status};

// Used by aeolian-sweep and the CLI, which import the solver only from the crate root.
pub use damper::{catalogue, DamperParams, CATALOGUE_NAMES};
pub use ebm::{
    solve as solve_ebm, Balance, DamperPowerForm, EbmError, EbmResult, EbmSettings, WindPowerSource,
};
pub use scene::set_path;
pub use simulate::ProbeHistory;
