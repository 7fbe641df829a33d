//! `quadsim export run.mcap --csv DIR`.

use std::path::PathBuf;

use clap::Args;
use quadsim_mcap::McapLog;

use crate::Failure;

/// `quadsim export <log> --csv <dir>`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The MCAP log.
    log: PathBuf,
    /// Folder for the CSV files (one per channel).
    #[arg(long, value_name = "DIR")]
    csv: PathBuf,
}

pub(crate) fn export(args: &ExportArgs) -> Result<(), Failure> {
    let log = McapLog::open(&args.log).map_err(Failure::bad_input)?;
    let files = log.export_csv(&args.csv).map_err(|e| Failure {
        code: 1,
        error: e.into(),
    })?;
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}
