//! `vehron model test`: a component on a trace of its input records.
//! Every step's output goes through the engine's own checks (the host's
//! slot checks); the outputs and channels can be written as CSV, and a
//! native twin run on the same setup and trace for comparison.

use super::kinds::{Battery, Hvac, Kind, Motor};
use super::{compare, params, read, trace};
use crate::args::ModelTestArgs;
use crate::error::CliError;
use crate::slots;
use std::time::{Duration, Instant};

pub(super) fn test(a: ModelTestArgs) -> Result<(), CliError> {
    let (bytes, display) = read(&a.file)?;
    let host = slots::new_host().map_err(CliError::run)?;
    let inspected = host.inspect(&bytes, &display).map_err(|e| CliError::slot_load(e.slot_error()))?;
    let slot = super::slot_of(&inspected, a.slot.as_deref());
    let given = params::gather(&a.params, a.params_file.as_deref())?;
    given.check(&inspected.info.params, &inspected.version, &display)?;
    let ctx = Ctx { a: &a, host: &host, bytes: &bytes, display: &display, params: &given.values, wit: format!("{}@{}", inspected.package, inspected.version) };
    match slot.as_str() {
        "battery" => run::<Battery>(&ctx),
        "hvac" => run::<Hvac>(&ctx),
        _ => run::<Motor>(&ctx),
    }
}

struct Ctx<'a> {
    a: &'a ModelTestArgs,
    host: &'a vehron_wasm_host::Host,
    bytes: &'a [u8],
    display: &'a str,
    params: &'a [(String, vehron_core::ParamValue)],
    wit: String,
}

/// What one model gave on the trace: per row its output fields and channels.
pub(super) struct Ran {
    pub fields: Vec<Vec<Option<f64>>>,
    pub channels: Vec<Vec<f64>>,
    pub step_time: Duration,
}

fn run<K: Kind>(c: &Ctx<'_>) -> Result<(), CliError> {
    if let Some(t) = c.a.tolerance.filter(|t| !(t.is_finite() && *t >= 0.0)) {
        return Err(CliError::input(format!("--tolerance {t}: expected a finite relative difference >= 0, e.g. 1e-9"), None));
    }
    let mut setup = K::reference_setup();
    super::setup::apply(&c.a.setup, K::SLOT, K::setup_fields(&mut setup))?;
    let trace = trace::read(&c.a.trace, K::SLOT, K::INPUTS)?;
    // A native twin that cannot be had is bad input: say so before the run.
    let twin = match c.a.against.as_deref() {
        None => None,
        Some(name) => Some(native::<K>(name, &setup)?),
    };
    let t0 = Instant::now();
    let mut model = K::load(c.host, c.bytes, c.display, &setup, c.params).map_err(|e| CliError::slot_load(e.slot_error()))?;
    let load = t0.elapsed();
    let ran = drive::<K>(&mut *model, &setup, &trace, c.display)?;
    let columns: Vec<String> = K::info(&*model).channels.iter().map(|ch| ch.column(K::SLOT).trim_start_matches(&format!("{}.", K::SLOT)).to_string()).collect();
    if let Some(out) = &c.a.out {
        super::outputs::write(out, K::OUTPUTS, &columns, &ran)?;
    }
    let n = trace.rows.len();
    println!("ok: {} ({} model, {}) ran {n} steps of {}; every output passed the engine's checks", c.display, K::SLOT, c.wit, trace.display);
    println!("{:.0} ns per step call (load {:.1} ms excluded)", ran.step_time.as_secs_f64() * 1e9 / n as f64, load.as_secs_f64() * 1e3);
    if let Some(out) = &c.a.out {
        println!("outputs: {} ({n} rows: step, {} output fields, {} channels)", out.display(), K::OUTPUTS.len(), columns.len());
    }
    if let Some((name, mut native)) = twin {
        let theirs = drive::<K>(&mut *native, &setup, &trace, &format!("native `{name}`"))?;
        compare::report(&name, K::OUTPUTS, &ran, &theirs, c.a.tolerance)?;
    }
    Ok(())
}

/// The native twin named by `--against` (`native`: the slot's first).
fn native<K: Kind>(name: &str, setup: &K::Setup) -> Result<(String, Box<K::Model>), CliError> {
    let known = || format!("the {} slot's native twins: native (= {}), {}", K::SLOT, K::NATIVE[0], K::NATIVE.join(", "));
    let chosen = if name == "native" {
        K::NATIVE[0]
    } else {
        K::NATIVE.iter().copied().find(|n| *n == name).ok_or_else(|| CliError::input(format!("--against `{name}`: no such native model"), Some(known())))?
    };
    let model = K::native(chosen, setup).map_err(|m| CliError::run(format!("native `{chosen}`: {m}")))?;
    Ok((chosen.to_string(), model))
}

/// Runs `model` over every row; the first output the checks refuse stops
/// it, named by its trace line.
fn drive<K: Kind>(model: &mut K::Model, setup: &K::Setup, trace: &trace::Trace, who: &str) -> Result<Ran, CliError> {
    let n_channels = K::info(model).channels.len();
    let mut ran = Ran { fields: Vec::with_capacity(trace.rows.len()), channels: Vec::with_capacity(trace.rows.len()), step_time: Duration::ZERO };
    let mut prev: Option<K::Output> = None;
    for (k, (line, cells)) in trace.rows.iter().enumerate() {
        let input = K::input(cells, setup, prev.as_ref());
        let mut channels = vec![0.0; n_channels];
        let t = Instant::now();
        let out = K::step(model, &input, &mut channels);
        ran.step_time += t.elapsed();
        let out = out.map_err(|e| CliError::run(format!("{}:{line}: step {} of the trace: {who}: {e}", trace.display, k + 1)))?;
        ran.fields.push(K::outputs(&out));
        ran.channels.push(channels);
        prev = Some(out);
    }
    Ok(ran)
}
