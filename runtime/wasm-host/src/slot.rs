//! What a slot kind is, and the one generic path every kind runs through
//! once loaded. A kind is one [`SlotKind`] definition (plus a line in
//! [`KINDS`]); a WIT version is one adapter module implementing [`Guest`]
//! for the kinds it has (`since_v0_1_0.rs`), picked by [`WitAdapter`].

use vehron_core::slots::{check_battery_output, check_hvac_output, BatteryInput, BatteryOutput, BatterySetup, HvacInput, HvacOutput, HvacSetup, ModelInfo, SlotError};
use wasmtime::component::InstancePre;
use wasmtime::Store;

use crate::error::{Ctx, LoadError, LoadErrorKind};
use crate::instance::{Instance, State};
use crate::since_v0_1_0 as v010;
use crate::{LoadStats, WIT_PACKAGE};

/// The WIT versions the host has an adapter for. Adding a version adds a
/// variant here, and the compiler then asks every kind to bind it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum WitAdapter {
    /// `vehron:models@0.1.x` (`wit/since_v0.1.0`).
    V0_1,
}

impl WitAdapter {
    /// The adapter for an exported package version (exact `MAJOR.MINOR.PATCH`,
    /// no pre-release), `None` when unsupported.
    pub fn for_version(v: &str) -> Option<WitAdapter> {
        // Build metadata (`+...`) does not change the interface.
        let core = v.split('+').next().unwrap_or("");
        let mut it = core.split('.');
        let numeric = |p: &str| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit());
        match (it.next(), it.next(), it.next(), it.next()) {
            (Some("0"), Some("1"), Some(p), None) if numeric(p) => Some(WitAdapter::V0_1),
            _ => None,
        }
    }

    /// The exact version the adapter's bindings were generated from.
    pub fn bound_version(self) -> &'static str {
        match self {
            WitAdapter::V0_1 => v010::VERSION,
        }
    }
}

/// One kind of slot: its WIT names, its core types, its output check.
pub(crate) trait SlotKind: Sized + 'static {
    /// Interface name inside `vehron:models`, e.g. `battery`.
    const INTERFACE: &'static str;
    /// World name, e.g. `battery-model`.
    const WORLD: &'static str;
    type Setup;
    type Input;
    type Output;
    fn check_output(o: &Self::Output) -> Result<(), SlotError>;
    /// Type-checks a component against this kind's world in `adapter`'s WIT.
    fn bind(adapter: WitAdapter, pre: InstancePre<State>) -> wasmtime::Result<Box<dyn GuestPre<Self>>>;
}

/// A component type-checked against a world, ready to instantiate.
pub(crate) trait GuestPre<S: SlotKind> {
    fn instantiate(&self, store: &mut Store<State>) -> wasmtime::Result<Box<dyn Guest<S>>>;
}

/// The calls of an instantiated guest, in core types.
pub(crate) trait Guest<S: SlotKind>: Send {
    fn describe(&self, store: &mut Store<State>) -> wasmtime::Result<ModelInfo>;
    fn init(&self, store: &mut Store<State>, setup: &S::Setup, params: &[(String, f64)]) -> wasmtime::Result<Result<(), String>>;
    fn step(&self, store: &mut Store<State>, input: &S::Input) -> wasmtime::Result<Result<S::Output, String>>;
    fn channels(&self, store: &mut Store<State>) -> wasmtime::Result<Vec<f64>>;
}

pub(crate) struct Battery;

impl SlotKind for Battery {
    const INTERFACE: &'static str = "battery";
    const WORLD: &'static str = "battery-model";
    type Setup = BatterySetup;
    type Input = BatteryInput;
    type Output = BatteryOutput;
    fn check_output(o: &BatteryOutput) -> Result<(), SlotError> {
        check_battery_output(o)
    }
    fn bind(adapter: WitAdapter, pre: InstancePre<State>) -> wasmtime::Result<Box<dyn GuestPre<Self>>> {
        match adapter {
            WitAdapter::V0_1 => v010::bind_battery(pre),
        }
    }
}

pub(crate) struct Hvac;

impl SlotKind for Hvac {
    const INTERFACE: &'static str = "hvac";
    const WORLD: &'static str = "hvac-model";
    type Setup = HvacSetup;
    type Input = HvacInput;
    type Output = HvacOutput;
    fn check_output(o: &HvacOutput) -> Result<(), SlotError> {
        check_hvac_output(o)
    }
    fn bind(adapter: WitAdapter, pre: InstancePre<State>) -> wasmtime::Result<Box<dyn GuestPre<Self>>> {
        match adapter {
            WitAdapter::V0_1 => v010::bind_hvac(pre),
        }
    }
}

/// A kind seen without its types, for code that meets a component before
/// knowing its slot (finding the export, inspection).
pub(crate) struct KindEntry {
    pub interface: &'static str,
    pub world: &'static str,
    /// Binds, instantiates and calls `describe` (no `init`).
    pub describe: fn(WitAdapter, InstancePre<State>, &mut Instance, &Ctx<'_>) -> Result<ModelInfo, LoadError>,
}

impl KindEntry {
    const fn of<S: SlotKind>() -> KindEntry {
        KindEntry { interface: S::INTERFACE, world: S::WORLD, describe: describe_only::<S> }
    }
}

/// Every slot kind the host fills.
pub(crate) const KINDS: &[KindEntry] = &[KindEntry::of::<Battery>(), KindEntry::of::<Hvac>()];

fn describe_only<S: SlotKind>(adapter: WitAdapter, pre: InstancePre<State>, inst: &mut Instance, ctx: &Ctx<'_>) -> Result<ModelInfo, LoadError> {
    let (guest, _) = instantiate::<S>(adapter, pre, inst, ctx)?;
    inst.call_load(|s| guest.describe(s)).map_err(|e| ctx.err(LoadErrorKind::Trap, format!("describe trapped: {e}")))
}

/// Binds a prepared component to kind `S`'s world and instantiates it;
/// also returns the exact interface name it was bound to.
pub(crate) fn instantiate<S: SlotKind>(adapter: WitAdapter, pre: InstancePre<State>, inst: &mut Instance, ctx: &Ctx<'_>) -> Result<(Box<dyn Guest<S>>, String), LoadError> {
    let wit_name = format!("{WIT_PACKAGE}/{}@{}", S::INTERFACE, adapter.bound_version());
    let gpre = S::bind(adapter, pre).map_err(|e| ctx.err(LoadErrorKind::WrongWorld, format!("its {} interface does not match {wit_name}: {e}", S::INTERFACE)))?;
    let guest = inst.call_load(|s| gpre.instantiate(s)).map_err(|e| ctx.err(LoadErrorKind::Instantiate, format!("instantiation failed: {e}")))?;
    Ok((guest, wit_name))
}

/// A loaded, initialised guest of kind `S`.
pub(crate) struct Loaded<S: SlotKind> {
    pub inst: Instance,
    pub guest: Box<dyn Guest<S>>,
    pub info: ModelInfo,
    pub stats: LoadStats,
}

impl<S: SlotKind> Loaded<S> {
    #[inline]
    pub fn step(&mut self, input: &S::Input) -> Result<S::Output, SlotError> {
        let guest = &self.guest;
        match self.inst.call(|s| guest.step(s, input))? {
            Ok(o) => {
                S::check_output(&o)?;
                Ok(o)
            }
            Err(m) => Err(SlotError::Guest(m)),
        }
    }

    pub fn channels(&mut self, out: &mut [f64]) -> Result<(), SlotError> {
        let declared = self.info.channels.len();
        if declared == 0 && out.is_empty() {
            return Ok(());
        }
        let guest = &self.guest;
        let v = self.inst.call(|s| guest.channels(s))?;
        if v.len() != declared || out.len() != declared {
            return Err(SlotError::BadOutput(format!("channels returned {} values; the model declares {declared} (buffer {})", v.len(), out.len())));
        }
        out.copy_from_slice(&v);
        Ok(())
    }
}
