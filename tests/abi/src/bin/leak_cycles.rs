//! `leak_cycles [CYCLES] [MODEL]`: CYCLES (default 10 000) instantiate / setupExperiment /
//! initialize / step / get, serialize, deserialize and set an FMU state / free cycles of every
//! FMU (or of MODEL), in one process, for a leak checker; for a model that serves Model
//! Exchange as well, as many Model Exchange cycles (instantiate / initialize / event and
//! continuous-time mode / states and derivatives / FMU state, serialized and restored / free):
//!
//! ```text
//! cargo build --release -p abi-tests --bin leak_cycles
//! valgrind --leak-check=full --error-exitcode=1 target/release/leak_cycles 10000
//! ```
//!
//! The instances get counting allocateMemory/freeMemory callbacks; the FMUs declare
//! canNotUseMemoryManagementFunctions="true", so both counts must be 0 (exit code 2 if not).

use std::time::Instant;

use abi_tests::prelude::{leak_cycle, leak_cycle_me, memory_calls, models, Fmu};

fn main() {
    let mut args = std::env::args().skip(1);
    let cycles: usize = args.next().map_or(10_000, |n| n.replace('_', "").parse().expect("CYCLES is a number"));
    let models: Vec<&str> = match args.next() {
        Some(m) => {
            vec![models().into_iter().find(|&x| x == m).unwrap_or_else(|| panic!("{m} is none of {:?}", models()))]
        }
        None => models(),
    };
    for model in &models {
        let fmu = Fmu::load(model);
        let began = Instant::now();
        for k in 0..cycles {
            leak_cycle(fmu, k);
        }
        println!("{model}: {cycles} cycles in {:.2} s ({})", began.elapsed().as_secs_f64(), fmu.path.display());
        if fmu.me.is_some() {
            let began = Instant::now();
            for k in 0..cycles {
                leak_cycle_me(fmu, k);
            }
            println!("{model}: {cycles} Model Exchange cycles in {:.2} s", began.elapsed().as_secs_f64());
        }
    }
    let (allocate, free) = memory_calls();
    println!("allocateMemory calls: {allocate}, freeMemory calls: {free}");
    if (allocate, free) != (0, 0) {
        eprintln!("the FMUs declare canNotUseMemoryManagementFunctions=\"true\" but called the memory callbacks");
        std::process::exit(2);
    }
}
