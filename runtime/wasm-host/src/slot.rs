//! What a slot kind is, and the one generic path every kind runs through
//! once loaded. A kind is one [`SlotKind`] impl pointing at its core
//! [`SlotDef`] (plus a line in [`KINDS`]); a WIT version is one adapter
//! module implementing [`Guest`] for the kinds it has (`since_v0_1_0.rs`,
//! `since_v0_2_0.rs`), picked by [`WitAdapter`].

use vehron_core::slots::{
    check_battery_output, check_hvac_output, check_motor_output, BatteryInput, BatteryOutput, BatterySetup, HvacInput, HvacOutput, HvacSetup, ModelInfo, MotorInput, MotorOutput, MotorSetup, SlotDef,
    SlotError, BATTERY_SLOT, HVAC_SLOT, MOTOR_SLOT,
};
use vehron_core::ParamValue;
use wasmtime::component::InstancePre;
use wasmtime::Store;

use crate::error::{Ctx, LoadError, LoadErrorKind};
use crate::instance::{Instance, State};
use crate::since_v0_1_0 as v010;
use crate::since_v0_2_0 as v020;
use crate::{LoadStats, WIT_PACKAGE};

/// The WIT versions the host has an adapter for. Adding a version adds a
/// variant here, and the compiler then asks every kind to bind it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum WitAdapter {
    /// `vehron:models@0.1.x` (`wit/since_v0.1.0`).
    V0_1,
    /// `vehron:models@0.2.x` (`wit/since_v0.2.0`).
    V0_2,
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
            (Some("0"), Some("2"), Some(p), None) if numeric(p) => Some(WitAdapter::V0_2),
            _ => None,
        }
    }

    /// The exact version the adapter's bindings were generated from.
    pub fn bound_version(self) -> &'static str {
        match self {
            WitAdapter::V0_1 => v010::VERSION,
            WitAdapter::V0_2 => v020::VERSION,
        }
    }

    /// The minor version of `0.x`, compared with [`SlotDef::since_minor`].
    pub fn minor(self) -> u32 {
        match self {
            WitAdapter::V0_1 => 1,
            WitAdapter::V0_2 => 2,
        }
    }

    /// Whether the WIT has table parameters.
    pub fn has_tables(self) -> bool {
        self.minor() >= 2
    }
}

/// One kind of slot: its core definition (names), its core types, its
/// output check and its binding per WIT version.
pub(crate) trait SlotKind: Sized + 'static {
    const DEF: SlotDef;
    type Setup;
    type Input;
    type Output: Copy;
    fn check_output(o: &Self::Output, input: &Self::Input) -> Result<(), SlotError>;
    /// Type-checks a component against this kind's world in `adapter`'s
    /// WIT. Only called for adapters at or after `DEF.since_minor`.
    fn bind(adapter: WitAdapter, pre: InstancePre<State>) -> wasmtime::Result<Box<dyn GuestPre<Self>>>;
}

/// A component type-checked against a world, ready to instantiate.
pub(crate) trait GuestPre<S: SlotKind> {
    fn instantiate(&self, store: &mut Store<State>) -> wasmtime::Result<Box<dyn Guest<S>>>;
}

/// The calls of an instantiated guest, in core types. The outer `Result`
/// is a trap; the inner one the guest's own error or a bad channel count.
pub(crate) trait Guest<S: SlotKind>: Send {
    fn describe(&self, store: &mut Store<State>) -> wasmtime::Result<ModelInfo>;
    /// `params`: the values the vehicle YAML gives, already checked. The
    /// output is the model's own rest state where its WIT has one.
    fn init(&self, store: &mut Store<State>, setup: &S::Setup, params: &[(String, ParamValue)]) -> wasmtime::Result<Result<Option<S::Output>, String>>;
    /// One window; writes the channel values into `channels` (the
    /// declared count).
    fn step(&self, store: &mut Store<State>, input: &S::Input, channels: &mut [f64]) -> wasmtime::Result<Result<S::Output, SlotError>>;
}

/// Copies a guest's channel values, refusing a count other than declared.
#[inline]
pub(crate) fn fill_channels(values: &[f64], out: &mut [f64]) -> Result<(), SlotError> {
    if values.len() != out.len() {
        return Err(SlotError::BadOutput(format!("the step result carries {} channel values; the model declares {}", values.len(), out.len())));
    }
    out.copy_from_slice(values);
    Ok(())
}

fn too_old<S: SlotKind>(adapter: WitAdapter) -> wasmtime::Error {
    wasmtime::Error::msg(format!("the {} slot is new in {WIT_PACKAGE}@0.{}.0, not in {}", S::DEF.name, S::DEF.since_minor, adapter.bound_version()))
}

pub(crate) struct Battery;

impl SlotKind for Battery {
    const DEF: SlotDef = BATTERY_SLOT;
    type Setup = BatterySetup;
    type Input = BatteryInput;
    type Output = BatteryOutput;
    fn check_output(o: &BatteryOutput, _: &BatteryInput) -> Result<(), SlotError> {
        check_battery_output(o)
    }
    fn bind(adapter: WitAdapter, pre: InstancePre<State>) -> wasmtime::Result<Box<dyn GuestPre<Self>>> {
        match adapter {
            WitAdapter::V0_1 => v010::bind_battery(pre),
            WitAdapter::V0_2 => v020::bind_battery(pre),
        }
    }
}

pub(crate) struct Hvac;

impl SlotKind for Hvac {
    const DEF: SlotDef = HVAC_SLOT;
    type Setup = HvacSetup;
    type Input = HvacInput;
    type Output = HvacOutput;
    fn check_output(o: &HvacOutput, _: &HvacInput) -> Result<(), SlotError> {
        check_hvac_output(o)
    }
    fn bind(adapter: WitAdapter, pre: InstancePre<State>) -> wasmtime::Result<Box<dyn GuestPre<Self>>> {
        match adapter {
            WitAdapter::V0_1 => v010::bind_hvac(pre),
            WitAdapter::V0_2 => v020::bind_hvac(pre),
        }
    }
}

pub(crate) struct Motor;

impl SlotKind for Motor {
    const DEF: SlotDef = MOTOR_SLOT;
    type Setup = MotorSetup;
    type Input = MotorInput;
    type Output = MotorOutput;
    fn check_output(o: &MotorOutput, input: &MotorInput) -> Result<(), SlotError> {
        check_motor_output(o, input.torque_request_nm)
    }
    fn bind(adapter: WitAdapter, pre: InstancePre<State>) -> wasmtime::Result<Box<dyn GuestPre<Self>>> {
        match adapter {
            WitAdapter::V0_1 => Err(too_old::<Self>(adapter)),
            WitAdapter::V0_2 => v020::bind_motor(pre),
        }
    }
}

/// A kind seen without its types, for code that meets a component before
/// knowing its slot (finding the export, inspection).
pub(crate) struct KindEntry {
    pub def: SlotDef,
    /// Binds, instantiates and calls `describe` (no `init`).
    pub describe: fn(WitAdapter, InstancePre<State>, &mut Instance, &Ctx<'_>) -> Result<ModelInfo, LoadError>,
}

impl KindEntry {
    const fn of<S: SlotKind>() -> KindEntry {
        KindEntry { def: S::DEF, describe: describe_only::<S> }
    }
}

/// Every slot kind the host fills, in the order of `vehron_core::SLOTS`
/// (a unit test holds them equal).
pub(crate) const KINDS: &[KindEntry] = &[KindEntry::of::<Battery>(), KindEntry::of::<Hvac>(), KindEntry::of::<Motor>()];

/// The kind whose WIT interface is `interface`.
pub(crate) fn kind_of_interface(interface: &str) -> Option<&'static KindEntry> {
    KINDS.iter().find(|k| k.def.wit_interface == interface)
}

fn describe_only<S: SlotKind>(adapter: WitAdapter, pre: InstancePre<State>, inst: &mut Instance, ctx: &Ctx<'_>) -> Result<ModelInfo, LoadError> {
    let (guest, _) = instantiate::<S>(adapter, pre, inst, ctx)?;
    inst.call_load(|s| guest.describe(s)).map_err(|e| ctx.err(LoadErrorKind::Trap, format!("describe trapped: {e}")))
}

/// Binds a prepared component to kind `S`'s world and instantiates it;
/// also returns the exact interface name it was bound to.
pub(crate) fn instantiate<S: SlotKind>(adapter: WitAdapter, pre: InstancePre<State>, inst: &mut Instance, ctx: &Ctx<'_>) -> Result<(Box<dyn Guest<S>>, String), LoadError> {
    let iface = S::DEF.wit_interface;
    let wit_name = format!("{WIT_PACKAGE}/{iface}@{}", adapter.bound_version());
    let gpre = S::bind(adapter, pre).map_err(|e| ctx.err(LoadErrorKind::WrongWorld, format!("its {iface} interface does not match {wit_name}: {e}")))?;
    let guest = inst.instantiate_load(|s| gpre.instantiate(s)).map_err(|(e, trapped)| match trapped {
        true => ctx.err(LoadErrorKind::Instantiate, format!("instantiation failed: {e}")),
        false => ctx.err(LoadErrorKind::WrongWorld, format!("its {iface} interface does not match {wit_name}: {e}")),
    })?;
    Ok((guest, wit_name))
}

/// A loaded, initialised guest of kind `S`.
pub(crate) struct Loaded<S: SlotKind> {
    pub inst: Instance,
    pub guest: Box<dyn Guest<S>>,
    pub info: ModelInfo,
    pub stats: LoadStats,
    /// The model's rest state from `init`, where its WIT has one.
    pub initial: Option<S::Output>,
    /// `step` calls so far (1-based numbers in messages).
    pub calls: u64,
}

impl<S: SlotKind> Loaded<S> {
    /// One window: the guest's output (checked) and its channel values in
    /// `channels`, whose length must be the declared count.
    #[inline]
    pub fn step(&mut self, input: &S::Input, channels: &mut [f64]) -> Result<S::Output, SlotError> {
        self.calls += 1;
        let declared = self.info.channels.len();
        if channels.len() != declared {
            return Err(SlotError::BadOutput(format!("the engine's channel buffer holds {} values; the model declares {declared}", channels.len())));
        }
        let guest = &self.guest;
        let o = self.inst.call(|s| guest.step(s, input, channels))??;
        S::check_output(&o, input)?;
        Ok(o)
    }
}
