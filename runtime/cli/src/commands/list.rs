use crate::error::CliError;
use crate::packaged;

pub fn list() -> Result<(), CliError> {
    for (title, kind) in [("Packaged vehicles", "vehicles"), ("Packaged testcases", "testcases"), ("Packaged drive cycles", "drive_cycles"), ("Packaged models", "models")] {
        println!("{title}:");
        if kind == "vehicles" || kind == "testcases" {
            packaged::stems(kind).iter().for_each(|stem| println!("  {stem}"));
        } else {
            packaged::of_kind(kind).for_each(|(name, _)| println!("  {name}"));
        }
        println!();
    }
    println!("Run one with: vehron run-example VEHICLE TESTCASE");
    Ok(())
}
