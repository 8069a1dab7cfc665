//! `vehron model inspect`: what a component is, without a slot.

use vehron_core::slots::ModelInfo;

use crate::error::{Ctx, LoadError, LoadErrorKind};
use crate::instance::Instance;
use crate::load::{check_description, finish_info};
use crate::slot::kind_of_interface;
use crate::{sha256_hex, Host};

/// What `vehron model inspect` prints.
#[derive(Debug, Clone)]
pub struct Inspection {
    pub path: String,
    pub sha256: String,
    pub size_bytes: u64,
    /// `vehron:models`.
    pub package: String,
    /// e.g. `0.1.0`.
    pub version: String,
    /// The slot it fills: `battery`, `hvac`, `motor`.
    pub slot: String,
    /// `battery-model`, `hvac-model` or `motor-model`.
    pub world: String,
    /// The exported interface, e.g. `vehron:models/battery@0.1.0`.
    pub interface: String,
    pub exports: Vec<String>,
    pub imports: Vec<String>,
    /// Imports WASI (gets the deterministic sandboxed WASI).
    pub uses_wasi: bool,
    /// `describe()`, with `source` filled and `param_values` the scalar
    /// defaults (table parameters have none).
    pub info: ModelInfo,
    /// Who signed it (`None`: unsigned); a signature that does not hold
    /// is refused before compiling, so one here holds.
    pub signer: Option<vehron_signing::Signer>,
}

impl Host {
    /// What a component is, without a slot: world, exports, imports, hash,
    /// and its `describe()` (instantiated with no init).
    pub fn inspect(&self, bytes: &[u8], display_path: &str) -> Result<Inspection, LoadError> {
        let sha = sha256_hex(bytes);
        let ctx = Ctx { path: display_path, sha: &sha };
        let pre = self.prepare(bytes, &ctx, None)?;
        let kind = kind_of_interface(&pre.export.interface).ok_or_else(|| ctx.err(LoadErrorKind::WrongWorld, format!("exports {}, which no slot takes", pre.export.full)))?;
        let mut inst = Instance::new(&self.engine, pre.needs_wasi, self.budget);
        let mut info = (kind.describe)(pre.adapter, pre.pre.clone(), &mut inst, &ctx)?;
        check_description(&info, &ctx)?;
        let defaults = info.params.iter().filter_map(|p| Some((p.name.clone(), vehron_core::ParamValue::Scalar(p.default_value?)))).collect();
        finish_info(&mut info, bytes, display_path, &sha, &pre.export, kind.def.wit_world, defaults, pre.signer.as_ref());
        self.remember(&pre.component, &sha, pre.code);
        Ok(Inspection {
            path: display_path.to_string(),
            sha256: sha,
            size_bytes: bytes.len() as u64,
            package: pre.export.package.clone(),
            version: pre.export.version.clone(),
            slot: kind.def.name.to_string(),
            world: kind.def.wit_world.to_string(),
            interface: pre.export.full.clone(),
            exports: pre.exports,
            imports: pre.imports,
            uses_wasi: pre.needs_wasi,
            info,
            signer: pre.signer,
        })
    }
}
