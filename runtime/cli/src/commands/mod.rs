//! One module per sub-command.

mod cache;
mod calibrate;
mod compare;
mod init;
mod list;
pub(crate) mod model;
pub(crate) mod run;
mod schema;
pub(crate) mod sweep;
pub(crate) mod sweep_emit;
mod validate;
mod verify;

use crate::args::{Cli, Command};
use crate::error::CliError;

pub fn dispatch(cli: Cli) -> Result<(), CliError> {
    if cli.no_cache {
        crate::slots::disable_cache();
    }
    match cli.command {
        Command::Init(a) => init::init(a),
        Command::Run(a) => run::run(a),
        Command::RunExample(a) => run::run_example(a),
        Command::ListExamples => list::list(),
        Command::Validate(a) => validate::validate(a),
        Command::Schema(a) => schema::schema(a),
        Command::Model(m) => model::model(m),
        Command::Calibrate(a) => calibrate::calibrate(a),
        Command::Cache(c) => cache::cache(c),
        Command::Verify(a) => verify::verify(a),
        Command::Compare(a) => compare::compare(a),
        Command::Sweep(a) => sweep::sweep(a),
        Command::Completions { shell } => {
            let mut cmd = <Cli as clap::CommandFactory>::command();
            clap_complete::generate(shell, &mut cmd, "vehron", &mut std::io::stdout());
            Ok(())
        }
    }
}
