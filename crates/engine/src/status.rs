//! How a run of a sweep ended: [`RunStatus`], the `status` column of the runs table, written
//! and read typed. The solver's [`Status`] covers the runs that ran; the engine adds the two
//! ways a grid point can end without an outcome (not a valid scene, a solver panic).

use aeolian_solver::Status;
use serde::{Deserialize, Serialize};
use std::fmt;

/// How a run of a sweep ended (the runs table's `status`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    /// The run ran to its end (duration, steady, wandering or decayed): its figures are measured.
    Ok,
    /// The vibration grew past the divergence bound, or a value stopped being finite.
    Diverged,
    /// The run could not start (no static equilibrium, or a step above the sagged limit).
    Failed,
    /// The run was cancelled (Ctrl-C, `--fail-fast`); it is not stored, and runs again.
    Cancelled,
    /// The grid point is not a valid scene (the error names the key).
    Invalid,
    /// The solver panicked (a bug); the sweep goes on.
    Panicked,
}

impl RunStatus {
    /// Every status, in the order of the enum.
    pub const ALL: [RunStatus; 6] = [
        RunStatus::Ok,
        RunStatus::Diverged,
        RunStatus::Failed,
        RunStatus::Cancelled,
        RunStatus::Invalid,
        RunStatus::Panicked,
    ];

    /// The name stored in the `status` column.
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Diverged => "diverged",
            RunStatus::Failed => "failed",
            RunStatus::Cancelled => "cancelled",
            RunStatus::Invalid => "invalid",
            RunStatus::Panicked => "panicked",
        }
    }

    /// The status of a stored name; `None` for a name no version wrote.
    pub fn parse(name: &str) -> Option<RunStatus> {
        RunStatus::ALL.into_iter().find(|s| s.as_str() == name)
    }

    /// Whether the run's figures are measured (only then are the results columns filled).
    pub fn is_ok(self) -> bool {
        self == RunStatus::Ok
    }
}

impl From<Status> for RunStatus {
    fn from(s: Status) -> RunStatus {
        match s {
            Status::Ok => RunStatus::Ok,
            Status::Diverged => RunStatus::Diverged,
            Status::Cancelled => RunStatus::Cancelled,
            Status::Failed => RunStatus::Failed,
        }
    }
}

impl fmt::Display for RunStatus {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_status_reads_back_as_itself_and_matches_its_serde_name() {
        for s in RunStatus::ALL {
            assert_eq!(RunStatus::parse(s.as_str()), Some(s));
            assert_eq!(serde_json::to_value(s).unwrap(), s.as_str());
        }
        assert_eq!(RunStatus::parse("OK"), None);
    }
}
