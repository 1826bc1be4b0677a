//! A fuzz run must not silence the panics of other threads, nor leave a silent hook behind.
//! (Its own binary: this test owns the process-wide panic hook.)

use std::sync::atomic::{AtomicUsize, Ordering};

use lightlab::fuzz::{Target, run, seeds, threads_fuzzing};

#[test]
fn fuzzing_keeps_other_threads_panics_reported() {
    static REPORTED: AtomicUsize = AtomicUsize::new(0);
    std::panic::set_hook(Box::new(|info| {
        if info.to_string().contains("a test's own panic") {
            REPORTED.fetch_add(1, Ordering::SeqCst);
        }
    }));
    // Two overlapping fuzz runs (as parallel tests make them), and a panic on a third thread
    // while both are in their mutation loops (they run until a deadline well after it).
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(2);
    let runs: Vec<_> = (0..2)
        .map(|i| {
            std::thread::spawn(move || {
                run(
                    Target::Preset,
                    &seeds(Target::Preset),
                    i,
                    u64::MAX,
                    Some(deadline),
                )
            })
        })
        .collect();
    while threads_fuzzing() < 2 {
        assert!(
            std::time::Instant::now() < deadline,
            "the runs never reached their mutation loops"
        );
        std::thread::yield_now();
    }
    let during = std::thread::spawn(|| panic!("a test's own panic, during the runs"));
    assert!(during.join().is_err());
    assert_eq!(threads_fuzzing(), 2, "the panic came after the runs");
    for r in runs {
        let report = r.join().expect("a fuzz run");
        assert!(report.crashes.is_empty(), "{:?}", report.crashes);
    }
    // And after them.
    let after = std::thread::spawn(|| panic!("a test's own panic, after the runs"));
    assert!(after.join().is_err());
    assert_eq!(REPORTED.load(Ordering::SeqCst), 2);
}
