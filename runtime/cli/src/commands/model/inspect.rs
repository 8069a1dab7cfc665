//! `vehron model inspect`: what a component is and what it declares.

use super::read;
use crate::error::CliError;
use crate::report::shown;
use crate::slots;
use serde_json::{json, Value};
use std::path::Path;
use vehron_core::slots::ModelInfo;
use vehron_core::ParamShape;

/// A component file (or a packaged model by name), read and inspected.
pub(crate) fn inspection(file: &Path) -> Result<vehron_wasm_host::Inspection, CliError> {
    let (bytes, display) = read(file)?;
    let host = slots::new_host().map_err(CliError::run)?;
    host.inspect(&bytes, &display).map_err(|e| CliError::input(e.to_string(), None))
}

pub(super) fn inspect(file: &Path, json: bool) -> Result<(), CliError> {
    let i = inspection(file)?;
    if json {
        let text = serde_json::to_string_pretty(&as_json(&i)).map_err(|e| CliError::run(format!("cannot write JSON: {e}")))?;
        println!("{text}");
        return Ok(());
    }
    println!("file       {}", i.path);
    println!("sha256     {}", i.sha256);
    println!("pin        wasm_sha256: \"{}\"   (paste beside wasm_file: to insist on this exact file)", i.sha256);
    match &i.signer {
        Some(s) => println!("signer     {} ({}); the signature holds", s.public_key.fingerprint(), s.public_key.to_text()),
        None => println!("signer     (unsigned)"),
    }
    println!("size       {} bytes", i.size_bytes);
    println!("world      {}:{}@{} ({})", i.package, i.world, i.version, i.interface);
    println!("slot       {} (WIT {}@{})", i.slot, i.package, i.version);
    println!("model      {} {} — {}", shown(&i.info.name), shown(&i.info.version), shown(&i.info.description));
    match &i.info.provenance {
        Some(p) => println!("provenance {}; licence {}{}", shown(&p.author), shown(&p.license), p.url.as_deref().map_or_else(String::new, |u| format!("; {}", shown(u)))),
        None => println!("provenance (not stated: WIT {} has no provenance)", i.version),
    }
    println!("wasi       {}", if i.uses_wasi { "imports WASI (runs in the locked-down deterministic WASI context)" } else { "none" });
    println!("exports    {}", i.exports.join(", "));
    println!("imports    {}", if i.imports.is_empty() { "(none)".to_string() } else { i.imports.join(", ") });
    print_params(&i.info);
    if !i.info.channels.is_empty() {
        println!("channels   {}", i.info.channels.iter().map(|c| format!("{} [{}]", shown(&c.name), shown(&c.unit))).collect::<Vec<_>>().join(", "));
    }
    Ok(())
}

/// One line per parameter: a scalar with its default, a table with its
/// axes (names and units, in order) and whether the YAML must give it.
fn print_params(info: &ModelInfo) {
    println!("parameters");
    for p in &info.params {
        match &p.shape {
            ParamShape::Scalar => {
                let default = p.default_value.map_or_else(|| "-".to_string(), |v| v.to_string());
                println!("  {:<24} {:>12} {:<6} {}", shown(&p.name), default, shown(&p.unit), shown(&p.description));
            }
            ParamShape::Table(axes) => {
                let over = axes.iter().map(|a| format!("{} [{}]", shown(&a.name), shown(&a.unit))).collect::<Vec<_>>().join(" × ");
                let need = if p.required { "required" } else { "optional" };
                println!("  {:<24} {:>12} {:<6} {} (table over {over}; {need})", shown(&p.name), "(table)", shown(&p.unit), shown(&p.description));
            }
        }
    }
}

/// Everything the text form prints, as one object whose keys keep this
/// order: file, sha256, size_bytes, package, world, version, slot, model
/// {name, version, description, provenance}, uses_wasi, exports, imports,
/// params [{name, unit, kind, default, axes, required, description}],
/// channels [{name, unit, column}], signer (null when unsigned, else
/// {fingerprint, public_key, valid}: a signature that does not hold is
/// refused, so `valid` is true). Text the model gave is passed as it
/// is (JSON escapes it); `provenance` is null where its WIT has none.
pub(crate) fn as_json(i: &vehron_wasm_host::Inspection) -> Value {
    let info = &i.info;
    let provenance = info.provenance.as_ref().map_or(Value::Null, |p| json!({"author": p.author, "license": p.license, "url": p.url}));
    let params: Vec<Value> = info
        .params
        .iter()
        .map(|p| {
            let (kind, axes) = match &p.shape {
                ParamShape::Scalar => ("scalar", Vec::new()),
                ParamShape::Table(axes) => ("table", axes.iter().map(|a| json!({"name": a.name, "unit": a.unit})).collect()),
            };
            json!({"name": p.name, "unit": p.unit, "kind": kind, "default": p.default_value, "axes": axes, "required": p.required, "description": p.description})
        })
        .collect();
    let channels: Vec<Value> = info.channels.iter().map(|c| json!({"name": c.name, "unit": c.unit, "column": c.column(&i.slot)})).collect();
    json!({
        "file": i.path,
        "sha256": i.sha256,
        "size_bytes": i.size_bytes,
        "package": i.package,
        "world": i.world,
        "version": i.version,
        "slot": i.slot,
        "model": {"name": info.name, "version": info.version, "description": info.description, "provenance": provenance},
        "uses_wasi": i.uses_wasi,
        "exports": i.exports,
        "imports": i.imports,
        "params": params,
        "channels": channels,
        "signer": i.signer.as_ref().map(|s| json!({"fingerprint": s.public_key.fingerprint(), "public_key": s.public_key.to_text(), "valid": true})),
    })
}
