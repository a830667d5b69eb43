//! What can go wrong, and how it is shown.

use motes_scene::SceneError;
use std::io::IsTerminal;

/// A failed command.
pub enum CliError {
    /// The scene (or an argument) is wrong: exit code 2.
    Scene(Box<SceneError>),
    /// An argument is wrong: exit code 2.
    Usage(String),
    /// Something failed while running (a blow-up, a write error): exit code 1.
    Run(String),
    /// Ctrl-C or SIGTERM stopped the run after a whole step; what was written is complete:
    /// exit code 130.
    Interrupted(String),
    /// The reader of our output went away (`| head`): stop quietly, exit code 0.
    PipeClosed,
}

impl CliError {
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Scene(_) | CliError::Usage(_) => 2,
            CliError::Run(_) => 1,
            CliError::Interrupted(_) => 130,
            CliError::PipeClosed => 0,
        }
    }

    pub fn print(&self) {
        match self {
            CliError::Scene(e) => {
                if std::io::stderr().is_terminal() {
                    eprintln!("{:?}", miette::Report::new(e.report()));
                } else {
                    eprint!("{}", e.plain());
                }
            }
            CliError::Usage(m) => eprintln!("motes: {m}"),
            CliError::Run(m) | CliError::Interrupted(m) => eprintln!("motes: {m}"),
            CliError::PipeClosed => {}
        }
    }
}

impl From<SceneError> for CliError {
    fn from(e: SceneError) -> Self {
        CliError::Scene(Box::new(e))
    }
}
