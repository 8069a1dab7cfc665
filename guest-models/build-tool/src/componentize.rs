//! Componentisation is vehron-author's (`vehron model build` uses the same
//! code, so a component encodes the same from either); this module only
//! turns its errors into this tool's `anyhow` errors, hint included.

use std::path::Path;

use anyhow::Result;
use vehron_author::AuthorError;
pub use vehron_author::componentize::{Adapter, Interface, WitWorld};

fn to_anyhow(e: AuthorError) -> anyhow::Error {
    match e.hint {
        Some(hint) => anyhow::anyhow!("{}\nhint: {hint}", e.message),
        None => anyhow::anyhow!(e.message),
    }
}

/// The world `world` of the WIT package in `dir`.
pub fn world(dir: &Path, world: &str) -> Result<WitWorld> {
    WitWorld::from_dir(dir, world).map_err(to_anyhow)
}

/// See [`vehron_author::componentize::componentize`].
pub fn componentize(core: &[u8], wit: Option<&WitWorld>, adapter: Adapter) -> Result<Vec<u8>> {
    vehron_author::componentize::componentize(core, wit, adapter).map_err(to_anyhow)
}

/// See [`vehron_author::componentize::inspect`].
pub fn inspect(bytes: &[u8]) -> Result<Interface> {
    vehron_author::componentize::inspect(bytes).map_err(to_anyhow)
}

/// See [`vehron_author::componentize::verify`].
pub fn verify(bytes: &[u8], wit: &WitWorld, adapter: Adapter) -> Result<Interface> {
    vehron_author::componentize::verify(bytes, wit, adapter).map_err(to_anyhow)
}
