//! Reading an input file without trusting it: only regular files, and
//! never more than the cap for its kind. `metadata().len()` is 0 for a
//! device or a FIFO, so the size is checked on the *opened* file and the
//! read itself stops at cap + 1 bytes.

use std::io::Read;
use std::path::Path;

/// Largest vehicle or testcase YAML file, bytes (4 MiB).
pub const MAX_YAML_BYTES: u64 = 4 << 20;
/// Largest drive-cycle CSV, bytes (32 MiB: about a million rows, a
/// ten-day trace at 1 Hz).
pub const MAX_CYCLE_CSV_BYTES: u64 = 32 << 20;
/// Largest motor efficiency map CSV, bytes (8 MiB).
pub const MAX_MOTOR_MAP_BYTES: u64 = 8 << 20;
/// Largest `.wasm` component file, bytes (16 MiB; the wasm host refuses
/// larger components passed as bytes too).
pub const MAX_WASM_BYTES: u64 = 16 << 20;
/// Largest table-parameter CSV, bytes (8 MiB, like a motor map).
pub const MAX_PARAM_TABLE_BYTES: u64 = 8 << 20;

/// What kind of input a file is: sets its cap and names it in messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    Yaml,
    DriveCycle,
    MotorMap,
    Wasm,
    ParamTable,
}

impl InputKind {
    /// From the `kind` a [`crate::FileSource`] is asked for.
    pub fn from_source_kind(kind: &str) -> Self {
        match kind {
            "drive_cycle" => Self::DriveCycle,
            "motor_map" => Self::MotorMap,
            "wasm" => Self::Wasm,
            "param_table" => Self::ParamTable,
            _ => Self::Yaml,
        }
    }

    pub fn cap_bytes(self) -> u64 {
        match self {
            Self::Yaml => MAX_YAML_BYTES,
            Self::DriveCycle => MAX_CYCLE_CSV_BYTES,
            Self::MotorMap => MAX_MOTOR_MAP_BYTES,
            Self::Wasm => MAX_WASM_BYTES,
            Self::ParamTable => MAX_PARAM_TABLE_BYTES,
        }
    }

    fn plural(self) -> &'static str {
        match self {
            Self::Yaml => "configuration files",
            Self::DriveCycle => "drive-cycle CSV files",
            Self::MotorMap => "motor-map CSV files",
            Self::Wasm => "`.wasm` model files",
            Self::ParamTable => "table-parameter CSV files",
        }
    }

    fn size_hint(self) -> &'static str {
        match self {
            Self::Yaml => "a vehicle or testcase file is a few kilobytes; is this the right file?",
            Self::DriveCycle => "a drive cycle is a few hundred kilobytes at most; is this the right file?",
            Self::MotorMap => "a motor map is a few kilobytes; is this the right file?",
            Self::Wasm => "a model component is a few megabytes at most; is this the right file?",
            Self::ParamTable => "a parameter table is a few kilobytes; is this the right file?",
        }
    }
}

/// Why a file was not read. The message names the file's kind and the
/// cap, never its contents.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadError {
    pub message: String,
    pub hint: Option<String>,
}

impl ReadError {
    fn new(message: impl Into<String>, hint: Option<&str>) -> Self {
        Self { message: message.into(), hint: hint.map(str::to_owned) }
    }
}

/// `O_NONBLOCK`, so opening a FIFO with no writer returns at once
/// instead of waiting; it changes nothing for a regular file.
#[cfg(target_os = "linux")]
const O_NONBLOCK: i32 = 0o4000;
#[cfg(all(unix, not(target_os = "linux")))]
const O_NONBLOCK: i32 = 0x0004;

fn open(path: &Path) -> std::io::Result<std::fs::File> {
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(O_NONBLOCK);
    }
    o.open(path)
}

/// What a non-regular file is, for the refusal.
fn file_type_name(t: std::fs::FileType) -> &'static str {
    if t.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a named pipe (FIFO)";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Reads a regular file of `kind`, refusing devices, pipes, sockets,
/// folders and anything over the kind's cap (checked on the opened file
/// and again while reading, so a growing file cannot slip through).
pub fn read_bounded(path: &Path, kind: InputKind) -> Result<Vec<u8>, ReadError> {
    let cap = kind.cap_bytes();
    let file = open(path).map_err(|e| ReadError::new(format!("cannot open: {}", crate::io_reason(&e)), None))?;
    let meta = file.metadata().map_err(|e| ReadError::new(format!("cannot read: {}", crate::io_reason(&e)), None))?;
    if !meta.file_type().is_file() {
        let what = file_type_name(meta.file_type());
        let hint = if meta.is_dir() { "name a file inside it" } else { "only regular files are read; name a file, not a device, pipe or socket" };
        return Err(ReadError::new(format!("is {what}, not a regular file"), Some(hint)));
    }
    if meta.len() > cap {
        return Err(too_large(Some(meta.len()), kind));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(cap + 1).read_to_end(&mut bytes).map_err(|e| ReadError::new(format!("cannot read: {}", crate::io_reason(&e)), None))?;
    if bytes.len() as u64 > cap {
        return Err(too_large(None, kind));
    }
    Ok(bytes)
}

fn too_large(len: Option<u64>, kind: InputKind) -> ReadError {
    let cap = kind.cap_bytes();
    let size = match len {
        Some(n) => format!("file is {n} bytes"),
        None => format!("file grew past {cap} bytes while being read"),
    };
    ReadError::new(format!("{size}; {} are limited to {cap} bytes ({} MiB)", kind.plural(), cap >> 20), Some(kind.size_hint()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_and_folders_are_refused_without_reading() {
        let e = read_bounded(Path::new("/dev/zero"), InputKind::Yaml).unwrap_err();
        assert_eq!(e.message, "is a character device, not a regular file");
        let e = read_bounded(Path::new("/"), InputKind::DriveCycle).unwrap_err();
        assert_eq!(e.message, "is a folder, not a regular file");
    }

    #[test]
    fn a_sparse_file_over_the_cap_is_refused_by_its_size() {
        let dir = std::env::temp_dir().join(format!("vehron-bounded-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("sparse.csv");
        std::fs::File::create(&p).unwrap().set_len(MAX_MOTOR_MAP_BYTES + 1).unwrap();
        let e = read_bounded(&p, InputKind::MotorMap).unwrap_err();
        assert!(e.message.contains("motor-map CSV files are limited to 8388608 bytes (8 MiB)"), "{e:?}");
        std::fs::File::create(&p).unwrap().set_len(MAX_MOTOR_MAP_BYTES).unwrap();
        assert_eq!(read_bounded(&p, InputKind::MotorMap).unwrap().len() as u64, MAX_MOTOR_MAP_BYTES);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
