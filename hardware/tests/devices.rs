//! The device files shipped in scenarios/devices load and plan the requests their comments say.

use airmotor_hardware::device::Device;
use airmotor_hardware::map::IoPlan;
use std::path::Path;

fn load(name: &str) -> Device {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios/devices")
        .join(name);
    Device::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_emulator_map_is_one_fc23_per_cycle() {
    let d = load("rig-emulator.toml");
    let plan = IoPlan::new(&d);
    assert_eq!(
        plan.describe(&plan.exchange),
        ["FC 23 write holding 0, read holding 1..4"]
    );
    let names: Vec<&str> = d.signals.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        names,
        ["valve_command", "adc_speed", "speed", "chamber_pressure"]
    );
}

#[test]
fn the_adam_example_writes_then_reads() {
    let d = load("adam-6024.toml");
    let plan = IoPlan::new(&d);
    assert_eq!(
        plan.describe(&plan.exchange),
        ["FC 16 write holding 10", "FC 3 read holding 0"]
    );
    assert_eq!(d.signal("adc_speed").unwrap().codec.decode(&[1600]), 800.0);
}
