//! Core wasm module → component (`wit-component`), and the checks a
//! component must pass before anyone ships it: WebAssembly 2.0 plus the
//! synchronous component model only, exactly the world's exports, and no
//! imports but the package's own type interfaces (and `wasi:*` when the
//! preview-1 adapter brought them in).
//!
//! `vehron model build` and the guest build tool (`vehron-guest-build`)
//! both use this module, so a model built either way is encoded the same.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use wasmparser::{Parser, Payload, Validator, WasmFeatures};
use wit_component::{ComponentEncoder, DecodedWasm, StringEncoding};
use wit_parser::{Resolve, SourceMap, WorldId};

use crate::error::AuthorError;

/// The import module name of WASI preview 1 in a core module.
const WASI_PREVIEW1_MODULE: &str = "wasi_snapshot_preview1";

/// What goes between a core module and the component model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Adapter {
    /// The module imports nothing but its WIT world (Rust on
    /// wasm32-unknown-unknown, C without WASI calls).
    None,
    /// The module imports WASI preview 1 and has no `_start` (a library):
    /// wasmtime 48's reactor adapter maps those imports to WASI 0.2, which
    /// the host's wasmtime-wasi 48 provides.
    WasiReactor,
}

impl fmt::Display for Adapter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Adapter::None => "none",
            Adapter::WasiReactor => "wasi-reactor",
        })
    }
}

impl FromStr for Adapter {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "none" => Ok(Adapter::None),
            "wasi-reactor" => Ok(Adapter::WasiReactor),
            other => Err(format!("unknown adapter '{other}': use none or wasi-reactor")),
        }
    }
}

/// One world of a parsed WIT package.
pub struct WitWorld {
    resolve: Resolve,
    world: WorldId,
    /// The world's name, e.g. `battery-model`.
    pub name: String,
    /// Where the WIT came from, for messages (a folder, or `vehron's WIT 0.2.0`).
    pub origin: String,
}

impl WitWorld {
    /// The world `world` of the WIT package in folder `dir`.
    pub fn from_dir(dir: &Path, world: &str) -> Result<WitWorld, AuthorError> {
        let mut resolve = Resolve::default();
        let (package, _) = resolve.push_dir(dir).map_err(|e| {
            AuthorError::new(format!("could not read the WIT package in {}: {e:#}", dir.display()))
                .with_hint("the folder must hold the .wit files of one package (vehron model new writes them to wit/)")
        })?;
        Self::select(resolve, package, world, dir.display().to_string())
    }

    /// The world `world` of a WIT package given as `(file name, text)`
    /// pairs (the copy built into the binary).
    pub fn from_files(origin: &str, files: &[(&str, &str)], world: &str) -> Result<WitWorld, AuthorError> {
        let mut map = SourceMap::default();
        for (name, text) in files {
            map.push_str(name, *text);
        }
        let bad = |e: String| AuthorError::new(format!("{origin}: invalid WIT: {e}"));
        let group = map.parse().map_err(|(_, e)| bad(e.to_string()))?;
        let mut resolve = Resolve::default();
        let package = resolve.push_group(group).map_err(|e| bad(e.to_string()))?;
        Self::select(resolve, package, world, origin.to_string())
    }

    fn select(resolve: Resolve, package: wit_parser::PackageId, world: &str, origin: String) -> Result<WitWorld, AuthorError> {
        let id = resolve.select_world(&[package], Some(world)).map_err(|e| {
            let worlds: Vec<&str> = resolve.packages[package].worlds.keys().map(String::as_str).collect();
            AuthorError::new(format!("no world '{world}' in {origin}: {e:#}")).with_hint(format!("the package has: {}", worlds.join(", ")))
        })?;
        Ok(WitWorld { resolve, world: id, name: world.to_string(), origin })
    }

    /// The interface names the world exports, e.g. `vehron:models/battery@0.2.0`.
    pub fn export_names(&self) -> Vec<String> {
        self.resolve.worlds[self.world].exports.keys().map(|k| self.resolve.name_world_key(k)).collect()
    }
}

/// The wasm features a component may use: WebAssembly 2.0 and the
/// synchronous component model. wasmtime 48 accepts these by default;
/// anything beyond (component-model async, GC, exceptions, threads) is
/// refused here, where the author can still fix it.
pub fn allowed_features() -> WasmFeatures {
    WasmFeatures::WASM2 | WasmFeatures::COMPONENT_MODEL
}

/// Whether a core module imports anything from WASI preview 1 (C built
/// against wasi-libc may or may not, depending on what it calls); an
/// unreadable module is an error.
pub fn imports_wasi_preview1(core: &[u8]) -> Result<bool, String> {
    for payload in Parser::new(0).parse_all(core) {
        let Payload::ImportSection(reader) = payload.map_err(|e| e.message().to_string())? else { continue };
        for import in reader.into_imports() {
            if import.map_err(|e| e.message().to_string())?.module == WASI_PREVIEW1_MODULE {
                return Ok(true);
            }
        }
    }
    Ok(false)
}

/// Makes a component from the core module `core`. With `embed`, the world's
/// type information is embedded first (C and Go modules come without it);
/// a module that already carries it (wit-bindgen's custom section) may be
/// given one too, the two are merged.
pub fn componentize(core: &[u8], embed: Option<&WitWorld>, adapter: Adapter) -> Result<Vec<u8>, AuthorError> {
    if Parser::is_component(core) {
        return Err(AuthorError::new("the input is already a component, not a core module"));
    }
    if !Parser::is_core_wasm(core) {
        return Err(AuthorError::new("the input is not a WebAssembly core module"));
    }
    let mut module = core.to_vec();
    if let Some(wit) = embed {
        wit_component::embed_component_metadata(&mut module, &wit.resolve, wit.world, StringEncoding::UTF8)
            .map_err(|e| AuthorError::new(format!("could not embed world '{}' in the core module: {e:#}", wit.name)))?;
    }
    let mut encoder = ComponentEncoder::default().validate(true).module(&module).map_err(|e| {
        AuthorError::new(format!("the core module does not fit its WIT world: {e:#}"))
            .with_hint("it needs the world's type information (a component-type section, or the world embedded from wit/) and exactly the world's exports")
    })?;
    if adapter == Adapter::WasiReactor {
        encoder = encoder
            .adapter(wasi_preview1_component_adapter_provider::WASI_SNAPSHOT_PREVIEW1_ADAPTER_NAME, wasi_preview1_component_adapter_provider::WASI_SNAPSHOT_PREVIEW1_REACTOR_ADAPTER)
            .map_err(|e| AuthorError::new(format!("could not load the WASI preview-1 reactor adapter: {e:#}")))?;
    }
    let component = encoder.encode().map_err(|e| {
        let text = format!("{e:#}");
        let err = AuthorError::new(format!("wit-component could not encode the component: {text}"));
        if adapter == Adapter::None && text.contains(WASI_PREVIEW1_MODULE) {
            err.with_hint("the module imports WASI preview 1: encode it with the wasi-reactor adapter")
        } else {
            err
        }
    })?;
    Validator::new_with_features(allowed_features())
        .validate_all(&component)
        .map_err(|e| AuthorError::new(format!("the component uses wasm features outside WebAssembly 2.0 + the synchronous component model: {e}")))?;
    Ok(component)
}

/// The imports and exports of a component, by name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Interface {
    pub imports: Vec<String>,
    pub exports: Vec<String>,
}

/// Decodes a component's world. Errors if `bytes` is not a valid component.
pub fn inspect(bytes: &[u8]) -> Result<Interface, AuthorError> {
    if !Parser::is_component(bytes) {
        if Parser::is_core_wasm(bytes) {
            return Err(AuthorError::new("this is a core wasm module, not a component"));
        }
        return Err(AuthorError::new("this is not WebAssembly"));
    }
    Validator::new_with_features(allowed_features())
        .validate_all(bytes)
        .map_err(|e| AuthorError::new(format!("invalid component, or one using features beyond WebAssembly 2.0 + the synchronous component model: {e}")))?;
    let decoded = wit_component::decode(bytes).map_err(|e| AuthorError::new(format!("could not decode the component's world: {e:#}")))?;
    let DecodedWasm::Component(resolve, world) = decoded else {
        return Err(AuthorError::new("this is a WIT package, not a component"));
    };
    let world = &resolve.worlds[world];
    let names = |keys: Vec<&wit_parser::WorldKey>| keys.into_iter().map(|k| resolve.name_world_key(k)).collect();
    Ok(Interface { imports: names(world.imports.keys().collect()), exports: names(world.exports.keys().collect()) })
}

/// Checks a component against the world it is meant to implement: the
/// same exports, and no imports beyond the WIT package's own type-only
/// interfaces, except `wasi:*` when `adapter` brought WASI in.
pub fn verify(bytes: &[u8], wit: &WitWorld, adapter: Adapter) -> Result<Interface, AuthorError> {
    let found = inspect(bytes)?;
    let expected = wit.export_names();
    if found.exports != expected {
        return Err(AuthorError::new(format!("the component exports [{}] but world '{}' exports [{}]", found.exports.join(", "), wit.name, expected.join(", "))));
    }
    let package_prefix = expected.first().and_then(|n| n.split_once('/')).map(|(p, _)| format!("{p}/")).unwrap_or_default();
    let foreign: Vec<&str> = found.imports.iter().map(String::as_str).filter(|n| !n.starts_with(&package_prefix)).filter(|n| !(adapter == Adapter::WasiReactor && n.starts_with("wasi:"))).collect();
    if !foreign.is_empty() {
        let err = AuthorError::new(format!("the component imports [{}], which world '{}' does not provide", foreign.join(", "), wit.name));
        return Err(if adapter == Adapter::None && foreign.iter().any(|n| n.starts_with("wasi:")) { err.with_hint("a WASI guest needs the wasi-reactor adapter") } else { err });
    }
    Ok(found)
}

#[cfg(test)]
mod tests;
