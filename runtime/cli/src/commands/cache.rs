//! `vehron cache info|clear`: the compiled-code cache of WebAssembly models.

use crate::args::CacheCommand;
use crate::error::CliError;

pub fn cache(c: CacheCommand) -> Result<(), CliError> {
    let Some(dir) = vehron_wasm_host::default_cache_dir() else {
        return Err(CliError::input("no compiled-code cache: neither XDG_CACHE_HOME nor HOME is set", None));
    };
    match c {
        CacheCommand::Info => {
            let i = vehron_wasm_host::cache_info(&dir);
            println!("folder     {}", i.dir.display());
            println!("entries    {}", i.entries);
            println!("size       {:.1} MiB of {} MiB (oldest entries are evicted beyond that)", i.bytes as f64 / (1u64 << 20) as f64, i.cap_bytes >> 20);
        }
        CacheCommand::Clear => {
            let (n, bytes) = vehron_wasm_host::clear_cache(&dir).map_err(|e| CliError::output(format!("cannot clear {}: {}", dir.display(), vehron_config::io_reason(&e))))?;
            println!("removed {n} entries ({:.1} MiB) from {}", bytes as f64 / (1u64 << 20) as f64, dir.display());
        }
    }
    Ok(())
}
