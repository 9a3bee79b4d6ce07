#![no_main]
use libfuzzer_sys::fuzz_target;
use voxen::scene::load::fuzz::Target;

fuzz_target!(|data: &[u8]| Target::Settings.run(data));
