//! `vehron model new|build|test|check|inspect|keygen|sign`: one file per sub-command.

mod build;
mod check;
mod compare;
pub(crate) mod inspect;
mod keygen;
mod kinds;
mod new;
mod outputs;
pub(crate) mod params;
mod setup;
mod sign;
mod test;
mod trace;

use crate::args::ModelCommand;
use crate::error::CliError;
use crate::packaged;
use std::path::Path;

pub fn model(m: ModelCommand) -> Result<(), CliError> {
    match m {
        ModelCommand::New(a) => new::new(a),
        ModelCommand::Build(a) => build::build(a),
        ModelCommand::Test(a) => test::test(a),
        ModelCommand::Inspect { file, json } => inspect::inspect(&file, json),
        ModelCommand::Keygen { output } => keygen::keygen(&output),
        ModelCommand::Sign { file, key, output } => sign::sign(&file, &key, output.as_deref()),
        ModelCommand::Check { file, slot, params, params_file } => check::check(&file, slot.as_deref(), &params, params_file.as_deref()),
    }
}

/// The slot to load a component into: the one its WIT world names, or
/// `--slot` when given (the load then refuses a component of another
/// kind, naming both).
fn slot_of(i: &vehron_wasm_host::Inspection, asked: Option<&str>) -> String {
    asked.unwrap_or(&i.slot).to_string()
}
/// The component's bytes and the name to show: the file when it exists
/// (read bounded: a device, FIFO or sparse giant is refused before it is
/// read), else a packaged model named by its file name (`ecm_2rc_battery`,
/// with or without `.wasm`, or the repository path `resources/models/NAME`).
pub(super) fn read(file: &Path) -> Result<(Vec<u8>, String), CliError> {
    let display = file.display().to_string();
    if std::fs::symlink_metadata(file).is_err() {
        return packaged_model(file).ok_or_else(|| {
            let models = packaged::of_kind("models").map(|(n, _)| n).filter(|n| n.ends_with(".wasm")).collect::<Vec<_>>().join(", ");
            CliError::input(format!("{display}: cannot read: no such file"), Some(format!("give a component file, or a packaged model by name: {models}")))
        });
    }
    vehron_config::read_bounded(file, vehron_config::InputKind::Wasm).map(|b| (b, display.clone())).map_err(|e| CliError::input(format!("{display}: {}", e.message), e.hint))
}

fn packaged_model(file: &Path) -> Option<(Vec<u8>, String)> {
    let parent = file.parent().map(Path::to_path_buf).unwrap_or_default();
    if !(parent.as_os_str().is_empty() || parent.ends_with("resources/models")) {
        return None;
    }
    let name = file.file_name()?.to_str()?;
    let name = if name.ends_with(".wasm") { name.to_string() } else { format!("{name}.wasm") };
    packaged::lookup("wasm", &name).map(|(n, b)| (b.to_vec(), format!("packaged:{n}")))
}
