use serde::{Deserialize, Serialize};

/// Which dynamics integrate the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BackendKind {
    /// A rapier rigid body (the real rigid-body physics; contacts with obstacles).
    #[default]
    Rapier,
    /// The paper's model (1), integrated with RK4 (no contacts).
    Model,
}

impl BackendKind {
    /// The name used in files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            BackendKind::Rapier => "rapier",
            BackendKind::Model => "model",
        }
    }
}

impl std::fmt::Display for BackendKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for BackendKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "rapier" => Ok(BackendKind::Rapier),
            "model" => Ok(BackendKind::Model),
            other => Err(format!("unknown backend \"{other}\"; valid: rapier, model")),
        }
    }
}
