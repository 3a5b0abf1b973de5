//! Peers side by side in one run: symdyn's generated code, symdyn's generic
//! runtime, dynibo and k, on the same URDF files and inputs, after checking
//! that they agree (see `support/peers.rs`).
//!
//! `cargo bench -p symdyn-benches --bench peers` (filter: `-- ur5e/inverse_dynamics`).
//! Results: `target/criterion/<robot>_<function>/<library>/new/estimates.json`;
//! `python3 scripts/bench_table.py` turns them into the BENCHMARKS.md tables.

use std::time::Duration;

use criterion::Criterion;

#[path = "support/peers.rs"]
mod peers;

use peers::{NI, ROBOTS, Visitor};

struct Timed<'a>(&'a mut Criterion);

impl Visitor for Timed<'_> {
    fn case<F: FnMut(usize)>(&mut self, robot: &str, function: &str, library: &str, mut f: F) {
        let mut group = self.0.benchmark_group(format!("{robot}/{function}"));
        group.bench_function(library, |b| {
            let mut i = 0usize;
            b.iter(|| {
                i = (i + 1) & (NI - 1);
                f(i)
            })
        });
        group.finish();
    }
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(60)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    for robot in ROBOTS {
        peers::robot_cases(robot, &mut Timed(&mut c));
    }
    c.final_summary();
}
