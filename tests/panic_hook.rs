//! A fuzz run must not silence the panics of other threads, nor leave a silent hook behind.
//! (Its own binary: this test owns the process-wide panic hook.)

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Barrier};

use lightlab::fuzz::{Target, run, seeds};

#[test]
fn fuzzing_keeps_other_threads_panics_reported() {
    static REPORTED: AtomicUsize = AtomicUsize::new(0);
    std::panic::set_hook(Box::new(|info| {
        if info.to_string().contains("a test's own panic") {
            REPORTED.fetch_add(1, Ordering::SeqCst);
        }
    }));
    // Two overlapping fuzz runs (as parallel tests make them), and a panic on a third thread
    // while they run.
    let start = Arc::new(Barrier::new(3));
    let runs: Vec<_> = (0..2)
        .map(|i| {
            let start = Arc::clone(&start);
            std::thread::spawn(move || {
                start.wait();
                run(Target::Preset, &seeds(Target::Preset), i, 3000, None)
            })
        })
        .collect();
    start.wait();
    // Let the runs get past their seeds and into their mutation loops.
    std::thread::sleep(std::time::Duration::from_millis(20));
    let during = std::thread::spawn(|| panic!("a test's own panic, during the runs"));
    assert!(during.join().is_err());
    for r in runs {
        let report = r.join().expect("a fuzz run");
        assert!(report.crashes.is_empty(), "{:?}", report.crashes);
    }
    // And after them.
    let after = std::thread::spawn(|| panic!("a test's own panic, after the runs"));
    assert!(after.join().is_err());
    assert_eq!(REPORTED.load(Ordering::SeqCst), 2);
}
