//! `aeolian-sweep`: grids of runs over scene keys, run in parallel into a Parquet dataset that
//! pyarrow, polars and DuckDB read as one table; resumable after any kill, and shardable over a
//! batch scheduler's job array. The solver stays free of files, threads and progress bars.
//!
//! - [`spec`]: the sweep file (format in its docs), [`grid`]: expansion, [`plan`]: run ids,
//!   checks before anything runs, shards.
//! - [`run`]: [`run_sweep`] (rayon, progress, Ctrl-C, `--fail-fast`); [`claim`]: one writer
//!   per run.
//! - [`compact`]: `aeolian compact`, a dataset's parts merged into a few files.
//! - [`check`]: `aeolian check`, a dataset verified against its checksums and its sweep.
//! - [`store`]: the dataset directory; [`columns`]: the runs table's columns, in one list;
//!   [`row`]: the row they are read from; [`read`]: reading it back; [`plot`](mod@plot): the PNG;
//!   [`paper`]: the paper's Tables III and IV beside a dataset's runs.

pub mod check;
pub mod claim;
pub mod columns;
pub mod compact;
pub mod grid;
pub mod paper;
pub mod place;
pub mod plan;
pub mod plot;
pub mod progress;
pub mod read;
pub mod report;
pub mod row;
pub mod run;
pub mod spec;
pub mod store;

pub use place::{place, PlaceOptions, PlaceReport};
pub use plot::{line_plot, loglog_plot, plot};
pub use read::{read_histories, read_runs, History};
pub use run::{parse_shard, run_sweep, run_sweep_with, SweepOptions, SweepReport};
pub use spec::{Sweep, SweepError};
