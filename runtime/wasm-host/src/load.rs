//! From bytes to a running guest: refuse what is not a component, is too
//! big, exports the wrong thing or imports what the host does not give;
//! compile (or take the cached code); instantiate, `describe`, `init`.
//! Every check runs before the guest executes a single instruction.

use std::time::{Duration, Instant};

use vehron_core::slots::{ModelInfo, ModelSource, SlotDef};
use vehron_core::ParamValue;
use wasmtime::component::{Component, InstancePre};

use crate::description::description_problem;
use crate::error::{Ctx, LoadError, LoadErrorKind};
use crate::instance::{Instance, State};
use crate::limits;
use crate::slot::{self, kind_of_interface, Loaded, SlotKind, WitAdapter, KINDS};
use crate::{sha256_hex, CodeSource, Host, LoadStats, SUPPORTED_RANGE, WIT_PACKAGE};

/// `ns:pkg/iface@version`, split.
#[derive(Debug, Clone)]
pub(crate) struct ExportName {
    pub full: String,
    pub package: String,
    pub interface: String,
    pub version: String,
}

pub(crate) fn parse_name(name: &str) -> Option<ExportName> {
    let (path, version) = match name.split_once('@') {
        Some((p, v)) => (p, v),
        None => (name, ""),
    };
    let (package, interface) = path.split_once('/')?;
    if !package.contains(':') {
        return None;
    }
    Some(ExportName { full: name.to_string(), package: package.to_string(), interface: interface.to_string(), version: version.to_string() })
}

/// [`SUPPORTED_RANGE`]: a version some adapter binds.
pub(crate) fn version_supported(v: &str) -> bool {
    WitAdapter::for_version(v).is_some()
}

/// A compiled component checked against the host: what it exports, what
/// it imports, ready to be bound to its world.
pub(crate) struct Prepared {
    pub pre: InstancePre<State>,
    pub component: Component,
    pub needs_wasi: bool,
    pub export: ExportName,
    pub adapter: WitAdapter,
    pub exports: Vec<String>,
    pub imports: Vec<String>,
    pub code: CodeSource,
    pub code_time: Duration,
    /// Who signed it (`None`: unsigned); a signature that does not hold
    /// was refused before compiling.
    pub signer: Option<vehron_signing::Signer>,
}

impl Host {
    /// Every check up to (not including) instantiation. `slot`: the
    /// interface the caller needs, `None` to take whichever kind it is.
    pub(crate) fn prepare(&self, bytes: &[u8], ctx: &Ctx<'_>, slot: Option<&SlotDef>) -> Result<Prepared, LoadError> {
        check_magic(bytes, ctx)?;
        limits::check_size(bytes).map_err(|m| ctx.err(LoadErrorKind::TooLarge, m))?;
        // Before the compiler: a changed file is named as tampered, not as
        // whatever the change broke.
        let signer = crate::trust::check_signature(bytes, ctx)?;
        let t = Instant::now();
        let (component, code) = self.compile(bytes, ctx.sha).map_err(|e| ctx.err(LoadErrorKind::Invalid, format!("is not a valid WebAssembly component: {e}")))?;
        let code_time = t.elapsed();
        let ty = component.component_type();
        let exports: Vec<String> = ty.exports(&self.engine).map(|(n, _)| n.to_string()).collect();
        let imports: Vec<String> = ty.imports(&self.engine).map(|(n, _)| n.to_string()).collect();
        let (export, adapter) = find_export(&exports, ctx)?;
        if let Some(def) = slot {
            if export.interface != def.wit_interface {
                let needs = format!("{WIT_PACKAGE}/{}@{}", def.wit_interface, adapter.bound_version().max(since(def)));
                return Err(ctx.err(LoadErrorKind::WrongWorld, format!("exports {} but the {} slot needs {needs}", export.full, def.name)));
            }
        }
        let needs_wasi = check_imports(&imports, ctx)?;
        let pre = self.instantiate_pre(&component, needs_wasi).map_err(|e| ctx.err(LoadErrorKind::BadImports, format!("its imports cannot be satisfied ({}): {e}", imports.join(", "))))?;
        Ok(Prepared { pre, component, needs_wasi, export, adapter, exports, imports, code, code_time, signer })
    }

    /// Loads a component of kind `S` and runs its `describe` and `init`.
    /// `params` are checked against the model's declarations first.
    pub(crate) fn load_slot<S: SlotKind>(&self, bytes: &[u8], display_path: &str, setup: &S::Setup, params: &[(String, ParamValue)]) -> Result<Loaded<S>, LoadError> {
        let t0 = Instant::now();
        let sha = sha256_hex(bytes);
        let ctx = Ctx { path: display_path, sha: &sha };
        let pre = self.prepare(bytes, &ctx, Some(&S::DEF))?;
        let mut inst = Instance::new(&self.engine, pre.needs_wasi, self.budget);
        let (guest, _) = slot::instantiate::<S>(pre.adapter, pre.pre.clone(), &mut inst, &ctx)?;
        let mut info = inst.call_load(|s| guest.describe(s)).map_err(|e| ctx.err(LoadErrorKind::Trap, format!("describe trapped: {e}")))?;
        check_description(&info, &ctx)?;
        // From here on, errors also name the model as it described itself.
        let named = |e: LoadError| LoadError { model: Some(crate::error::model_label(&info)), ..e };
        let resolved = crate::params::resolve(&info.params, params, pre.adapter).map_err(|p| named(ctx.err(LoadErrorKind::BadParams, p.message)))?;
        let initial = match inst.call_load(|s| guest.init(s, setup, params)) {
            Ok(Ok(initial)) => initial,
            Ok(Err(m)) => return Err(named(ctx.err(LoadErrorKind::GuestInit, format!("init failed: {m}")))),
            Err(e) => return Err(named(ctx.err(LoadErrorKind::Trap, format!("init trapped: {e}")))),
        };
        finish_info(&mut info, bytes, display_path, &sha, &pre.export, S::DEF.wit_world, resolved, pre.signer.as_ref());
        let code = self.remember(&pre.component, &sha, pre.code);
        let stats = LoadStats { code, code_time: pre.code_time, total_time: t0.elapsed() };
        Ok(Loaded { inst, guest, info, stats, initial, calls: 0 })
    }

    /// Compiled code for `bytes`: from the cache when it holds a verified
    /// entry, else compiled now (and cached).
    fn compile(&self, bytes: &[u8], sha: &str) -> wasmtime::Result<(Component, CodeSource)> {
        if let Some(c) = self.code_cache().and_then(|cache| cache.load(&self.engine, sha)) {
            return Ok((c, CodeSource::Cache));
        }
        let c = Component::from_binary(&self.engine, bytes)?;
        Ok((c, CodeSource::CompiledUncached))
    }

    /// Writes the compiled code of an accepted component to the cache (a
    /// refused one is never cached); returns where its code came from.
    pub(crate) fn remember(&self, component: &Component, sha: &str, code: CodeSource) -> CodeSource {
        if code == CodeSource::Cache {
            return code;
        }
        match self.code_cache() {
            Some(cache) if cache.store(component, sha) => CodeSource::Compiled,
            _ => CodeSource::CompiledUncached,
        }
    }

    fn instantiate_pre(&self, component: &Component, needs_wasi: bool) -> wasmtime::Result<InstancePre<State>> {
        let linker = if needs_wasi { &self.wasi_linker } else { &self.plain_linker };
        linker.instantiate_pre(component)
    }
}

/// The first version that has a slot, e.g. `0.2.0` for the motor.
fn since(def: &SlotDef) -> &'static str {
    if def.since_minor >= 2 {
        crate::since_v0_2_0::VERSION
    } else {
        crate::since_v0_1_0::VERSION
    }
}

/// Our export among a component's exports, and the adapter of its version.
fn find_export(exports: &[String], ctx: &Ctx<'_>) -> Result<(ExportName, WitAdapter), LoadError> {
    let ours: Vec<ExportName> = exports.iter().filter_map(|e| parse_name(e)).filter(|p| p.package == WIT_PACKAGE && kind_of_interface(&p.interface).is_some()).collect();
    let Some(first) = ours.first() else {
        let list = if exports.is_empty() { "nothing".to_string() } else { exports.join(", ") };
        let kinds = KINDS.iter().map(|k| k.def.wit_interface).collect::<Vec<_>>().join(", ");
        return Err(ctx.err(LoadErrorKind::WrongWorld, format!("exports {list}, not a {WIT_PACKAGE} {kinds} interface (supported: {SUPPORTED_RANGE})")));
    };
    let Some(adapter) = WitAdapter::for_version(&first.version) else {
        let v = if first.version.is_empty() { "(unversioned)".to_string() } else { first.version.clone() };
        return Err(ctx.err(
            LoadErrorKind::UnsupportedVersion,
            format!("exports {}, built against an unsupported version {WIT_PACKAGE}@{v} of the WIT (supported: {SUPPORTED_RANGE}); rebuild the model against wit/since_v0.2.0", first.full),
        ));
    };
    let def = kind_of_interface(&first.interface).map(|k| k.def).expect("filtered above");
    if adapter.minor() < def.since_minor {
        return Err(ctx.err(
            LoadErrorKind::WrongWorld,
            format!("exports {}, but the {} slot is new in {WIT_PACKAGE}@{}; rebuild the model against wit/since_v0.2.0 (world {})", first.full, def.name, since(&def), def.wit_world),
        ));
    }
    if ours.len() > 1 {
        return Err(ctx.err(
            LoadErrorKind::WrongWorld,
            format!("exports several model interfaces ({}); a component must fill exactly one slot", ours.iter().map(|o| o.full.as_str()).collect::<Vec<_>>().join(", ")),
        ));
    }
    Ok((first.clone(), adapter))
}

/// Only WASI preview 2 and the type-only `types` interface may be
/// imported; returns whether WASI is.
fn check_imports(imports: &[String], ctx: &Ctx<'_>) -> Result<bool, LoadError> {
    let mut needs_wasi = false;
    let mut refused = Vec::new();
    for name in imports {
        if let Some(p) = parse_name(name) {
            if p.package.starts_with("wasi:") && p.version.starts_with("0.2.") {
                needs_wasi = true;
                continue;
            }
            if p.package == WIT_PACKAGE && p.interface == "types" && version_supported(&p.version) {
                continue;
            }
        }
        refused.push(name.clone());
    }
    if !refused.is_empty() {
        return Err(
            ctx.err(LoadErrorKind::BadImports, format!("imports {} which the host does not provide (a model may import nothing, or WASI preview 2 interfaces wasi:*@0.2.x)", refused.join(", ")))
        );
    }
    Ok(needs_wasi)
}

/// Refuses a description whose names, units or provenance the host cannot
/// use (see `description.rs`).
pub(crate) fn check_description(info: &ModelInfo, ctx: &Ctx<'_>) -> Result<(), LoadError> {
    match description_problem(info) {
        None => Ok(()),
        Some(m) => Err(ctx.err(LoadErrorKind::InvalidDescription, format!("invalid description from describe: {m}"))),
    }
}

fn check_magic(bytes: &[u8], ctx: &Ctx<'_>) -> Result<(), LoadError> {
    if bytes.len() < 8 || &bytes[0..4] != b"\0asm" {
        return Err(ctx.err(
            LoadErrorKind::NotWasm,
            "is not a WebAssembly file (no \\0asm header); a model must be a WebAssembly component (.wasm) exporting a vehron:models slot interface (battery, hvac or motor)",
        ));
    }
    match bytes[4..8] {
        [1, 0, 0, 0] => Err(ctx.err(
            LoadErrorKind::CoreModule,
            "is a core WebAssembly module, not a component; `vehron model build DIR` builds a model project (from `vehron model new`) into a component; a module built with other tools must be made a component exporting a vehron:models slot interface (with the wasi_snapshot_preview1 reactor adapter if it imports WASI), or be built for wasm32-wasip2",
        )),
        [_, _, 1, 0] => Ok(()),
        _ => Err(ctx.err(LoadErrorKind::Invalid, format!("is a WebAssembly binary of unknown version/layer {:?}", &bytes[4..8]))),
    }
}

/// Fills what the host knows of a loaded model: where it came from and
/// the parameter values its `init` worked with.
#[allow(clippy::too_many_arguments)]
pub(crate) fn finish_info(
    info: &mut ModelInfo,
    bytes: &[u8],
    path: &str,
    sha: &str,
    export: &ExportName,
    world: &str,
    param_values: Vec<(String, ParamValue)>,
    signer: Option<&vehron_signing::Signer>,
) {
    info.kind = "wasm".into();
    info.source = Some(ModelSource {
        path: path.to_string(),
        size_bytes: bytes.len() as u64,
        sha256: sha.to_string(),
        wit_package: format!("{}@{}", export.package, export.version),
        world: world.to_string(),
        signer: signer.map(crate::trust::model_signer),
    });
    info.param_values = param_values;
}
