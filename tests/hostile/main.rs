//! Hostile inputs through the real `vehron` binary: each module is one
//! way a shared case, a file or a model could hang, exhaust memory, leak
//! a file or destroy a run (issue "bare clone and hostile input").
//! Every run here has a timeout and a peak-memory reading
//! ([`common::Run`]), so a regression fails instead of hanging CI.

mod charging;
#[allow(dead_code)] // each module uses a different part of it
mod common;
mod derate;
mod files;
mod guests_v0_2;
mod heat_pump;
mod limits;
mod names;
mod outputs;
mod overspeed;
mod package;
mod physics;
mod recorder;
mod regen_path;
mod road_load;
mod soc_basis;
mod tables;
mod wasm;
mod wasm_v0_2;
