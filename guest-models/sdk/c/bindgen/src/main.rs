//! Generates the C SDK's canonical-ABI bindings: wit-bindgen-c's output
//! for every world of one WIT package, one folder per world.
//!
//! usage: vehron-c-bindgen <wit-dir> <out-dir>
//!
//! Writes `<out-dir>/<world_snake>/{<world_snake>.c, <world_snake>.h,
//! <world_snake>_component_type.o}` for each world, overwriting.
use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use wit_bindgen_core::wit_parser::Resolve;
use wit_bindgen_core::Files;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [wit, out] = args.as_slice() else {
        bail!("usage: vehron-c-bindgen <wit-dir> <out-dir>");
    };
    let mut resolve = Resolve::default();
    let (pkg, _) = resolve
        .push_path(wit)
        .with_context(|| format!("parsing WIT at {wit}"))?;
    // Sorted by name, so the output does not depend on declaration order.
    let mut worlds: Vec<(String, _)> = resolve.packages[pkg]
        .worlds
        .iter()
        .map(|(name, id)| (name.clone(), *id))
        .collect();
    worlds.sort();
    if worlds.is_empty() {
        bail!("the WIT package at {wit} declares no world");
    }
    for (name, world_id) in worlds {
        let mut files = Files::default();
        wit_bindgen_c::Opts::default()
            .build()
            .generate(&mut resolve, world_id, &mut files)?;
        let dir = PathBuf::from(out).join(name.replace('-', "_"));
        std::fs::create_dir_all(&dir)?;
        for (file, bytes) in files.iter() {
            let path = dir.join(file);
            std::fs::write(&path, bytes)
                .with_context(|| format!("writing {}", path.display()))?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
