//! Scaling study: how generation, compilation and run time grow with the robot.
//!
//! `cargo bench -p symdyn-benches --bench scaling -- full` measures random serial chains and
//! trees (`support/random_urdf.rs`, fixed seed) of n = 2, 4, 6, 8, 12, 16, 24
//! and 32 moving joints; without `full` (as under a plain `cargo bench`) only
//! n = 2, 4, 6. For each robot:
//!
//! - generation of the whole module, in process: wall time, peak heap (a
//!   counting global allocator), lines, operation counts per function;
//! - the module that is compiled: all functions up to n = [`FULL_UP_TO`];
//!   above, without `christoffel` and `coriolis_matrix` (n³ outputs; their
//!   counts are still reported), generated again with `Options::skip`;
//! - `rustc --edition 2021 --crate-type lib -C opt-level=3 --emit obj` of that
//!   module, wall time;
//! - run time of each generated function against the generic runtime
//!   (`GenericRobot`: RNE, CRBA, CRBA + Cholesky, Echeandia-Wensing), in a
//!   harness crate written to `target/scaling/harness` (one binary per robot,
//!   built with `cargo build --release`), which checks agreement first.
//!
//! Results: `benches/results/scaling_robots.csv`,
//! `benches/results/scaling_functions.csv` and the PNG plots beside them
//! (a quick run writes to `target/scaling/results` instead).

use std::alloc::{GlobalAlloc, Layout, System};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use symdyn::codegen::{Function, Options, generate};
use symdyn::runtime::Model;

#[path = "support/random_urdf.rs"]
mod random_urdf;
#[path = "support/scaling_plots.rs"]
mod scaling_plots;

use random_urdf::{Shape, random_robot};

/// Largest n whose module is compiled and timed with Christoffel symbols and
/// the Coriolis matrix.
const FULL_UP_TO: usize = 12;
const SEED: u64 = 7;

struct Counting;
static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = CURRENT.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        CURRENT.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// One function of one robot.
pub struct FnRow {
    pub name: String,
    pub ops: usize,
    pub statements: usize,
    pub parts: usize,
    /// ns per call: generated, generic (None where not compiled).
    pub times: Option<(f64, f64)>,
}

/// One robot.
pub struct RobotRow {
    pub shape: Shape,
    pub n: usize,
    pub gen_all_s: f64,
    pub peak_all_mb: f64,
    pub lines_all: usize,
    pub gen_compiled_s: f64,
    pub lines_compiled: usize,
    pub full: bool,
    pub compile_s: f64,
    pub functions: Vec<FnRow>,
}

/// The workspace root (this package is its `benches/` directory).
fn root() -> PathBuf {
    let benches = Path::new(env!("CARGO_MANIFEST_DIR"));
    benches.parent().unwrap_or(benches).to_path_buf()
}

fn generate_timed(model: &Model, opts: &Options) -> (symdyn::codegen::Generated, f64, f64) {
    let base = CURRENT.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let t = Instant::now();
    let g = generate(model, opts).expect("generates");
    let dt = t.elapsed().as_secs_f64();
    let peak = (PEAK.load(Ordering::Relaxed) - base) as f64 / 1e6;
    (g, dt, peak)
}

fn rustc_obj(file: &Path, out: &Path) -> f64 {
    let t = Instant::now();
    let status = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .args([
            "--edition",
            "2021",
            "--crate-type",
            "lib",
            "-C",
            "opt-level=3",
        ])
        .args(["--emit", "obj", "-o"])
        .arg(out)
        .arg(file)
        .status()
        .expect("rustc runs");
    assert!(status.success(), "rustc failed on {}", file.display());
    t.elapsed().as_secs_f64()
}

fn harness_main(name: &str, module: &Path, urdf: &Path, tip: &str, full: bool) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        r#"// Written by benches/scaling.rs: generated `{name}` against the generic runtime.
#[allow(dead_code, clippy::all)]
mod m {{
    include!({module:?});
}}
use std::hint::black_box;
use symdyn_runtime::{{Dynamics, GenericRobot, JointVector, Kinematics, Model}};
const N: usize = m::DOF;
const NI: usize = 16;

fn lcg(state: &mut u64) -> f64 {{
    *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}}

/// ns per call of `f` and `g`, median of 11 alternating batches of >= 2 ms.
fn time2(mut f: impl FnMut(usize), mut g: impl FnMut(usize)) -> (f64, f64) {{
    let mut iters = 1usize;
    loop {{
        let t = std::time::Instant::now();
        for i in 0..iters {{ f(i % NI); g(i % NI); }}
        if t.elapsed().as_secs_f64() > 4e-3 {{ break; }}
        iters *= 2;
    }}
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for _ in 0..11 {{
        let t = std::time::Instant::now();
        for i in 0..iters {{ f(i % NI); }}
        a.push(t.elapsed().as_secs_f64() * 1e9 / iters as f64);
        let t = std::time::Instant::now();
        for i in 0..iters {{ g(i % NI); }}
        b.push(t.elapsed().as_secs_f64() * 1e9 / iters as f64);
    }}
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    (a[5], b[5])
}}

fn close(what: &str, a: &[f64], b: &[f64], tol: f64) {{
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let err = a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(err <= tol * scale, "{{what}}: generated and generic differ by {{err:e}} (scale {{scale:e}})");
}}

fn main() {{
    let model = Model::from_urdf_file({urdf:?}).unwrap();
    let r = GenericRobot::<N>::new(model, Some({tip:?})).unwrap();
    let mut st = 1u64;
    let q: Vec<[f64; N]> = (0..NI).map(|_| std::array::from_fn(|_| 0.5 * lcg(&mut st))).collect();
    let qd: Vec<[f64; N]> = (0..NI).map(|_| std::array::from_fn(|_| lcg(&mut st))).collect();
    let qdd: Vec<[f64; N]> = (0..NI).map(|_| std::array::from_fn(|_| lcg(&mut st))).collect();
    let tau: Vec<[f64; N]> = (0..NI).map(|_| std::array::from_fn(|_| lcg(&mut st))).collect();
    let v = |x: &Vec<[f64; N]>| x.iter().map(|a| JointVector::<N>::from(*a)).collect::<Vec<_>>();
    let (qv, qdv, qddv, tauv) = (v(&q), v(&qd), v(&qdd), v(&tau));
    let rows = |x: &symdyn_runtime::JointMatrix<N>| (0..N * N).map(|k| x[(k / N, k % N)]).collect::<Vec<f64>>();
    for i in 0..NI {{
        let fk: Vec<f64> = m::fk(&q[i]).iter().flatten().copied().collect();
        let gfk: Vec<f64> = r.fk(&qv[i]).to_homogeneous().iter().flatten().copied().collect();
        close("fk", &fk, &gfk, 1e-9);
        let j: Vec<f64> = m::jacobian(&q[i]).iter().flatten().copied().collect();
        let gj = r.jacobian(&qv[i]);
        let gj: Vec<f64> = (0..6 * N).map(|k| gj[(k / N, k % N)]).collect();
        close("jacobian", &j, &gj, 1e-9);
        close("mass_matrix", &m::mass_matrix(&q[i]).iter().flatten().copied().collect::<Vec<_>>(), &rows(&r.mass_matrix(&qv[i])), 1e-9);
        close("gravity", &m::gravity(&q[i]), r.gravity(&qv[i]).as_slice(), 1e-9);
        close("inverse_dynamics", &m::inverse_dynamics(&q[i], &qd[i], &qdd[i]), r.inverse_dynamics(&qv[i], &qdv[i], &qddv[i]).as_slice(), 1e-9);
        close("forward_dynamics", &m::forward_dynamics(&q[i], &qd[i], &tau[i]), r.forward_dynamics(&qv[i], &qdv[i], &tauv[i]).as_slice(), 1e-6);
"#
    );
    if full {
        s.push_str(
            r#"        close("coriolis_matrix", &m::coriolis_matrix(&q[i], &qd[i]).iter().flatten().copied().collect::<Vec<_>>(), &rows(&r.coriolis_matrix(&qv[i], &qdv[i])), 1e-9);
        close("christoffel", &m::christoffel(&q[i]).iter().flatten().flatten().copied().collect::<Vec<_>>(), &r.christoffel(&qv[i]).iter().flatten().flatten().copied().collect::<Vec<_>>(), 1e-9);
"#,
        );
    }
    s.push_str(
        r#"    }
    let p = |name: &str, t: (f64, f64)| println!("{name} {} {}", t.0, t.1);
    p("fk", time2(|i| { black_box(m::fk(black_box(&q[i]))); }, |i| { black_box(r.fk(black_box(&qv[i]))); }));
    p("jacobian", time2(|i| { black_box(m::jacobian(black_box(&q[i]))); }, |i| { black_box(r.jacobian(black_box(&qv[i]))); }));
    p("mass_matrix", time2(|i| { black_box(m::mass_matrix(black_box(&q[i]))); }, |i| { black_box(r.mass_matrix(black_box(&qv[i]))); }));
    p("gravity", time2(|i| { black_box(m::gravity(black_box(&q[i]))); }, |i| { black_box(r.gravity(black_box(&qv[i]))); }));
    p("inverse_dynamics", time2(|i| { black_box(m::inverse_dynamics(black_box(&q[i]), &qd[i], &qdd[i])); }, |i| { black_box(r.inverse_dynamics(black_box(&qv[i]), &qdv[i], &qddv[i])); }));
    p("forward_dynamics", time2(|i| { black_box(m::forward_dynamics(black_box(&q[i]), &qd[i], &tau[i])); }, |i| { black_box(r.forward_dynamics(black_box(&qv[i]), &qdv[i], &tauv[i])); }));
"#,
    );
    if full {
        s.push_str(
            r#"    p("coriolis_matrix", time2(|i| { black_box(m::coriolis_matrix(black_box(&q[i]), &qd[i])); }, |i| { black_box(r.coriolis_matrix(black_box(&qv[i]), &qdv[i])); }));
    p("christoffel", time2(|i| { black_box(m::christoffel(black_box(&q[i]))); }, |i| { black_box(r.christoffel(black_box(&qv[i]))); }));
"#,
        );
    }
    s.push_str("}\n");
    s
}

fn main() {
    let full_study = std::env::args().any(|a| a == "full");
    let ns: &[usize] = if full_study {
        &[2, 4, 6, 8, 12, 16, 24, 32]
    } else {
        eprintln!(
            "scaling: quick run (n = 2, 4, 6); `cargo bench -p symdyn-benches --bench scaling -- full` for all"
        );
        &[2, 4, 6]
    };
    let work = root().join("target/scaling");
    let harness = work.join("harness");
    for d in ["urdf", "gen", "obj", "harness/src/bin"] {
        std::fs::create_dir_all(work.join(d)).unwrap();
    }
    let _ = std::fs::remove_dir_all(harness.join("src/bin"));
    std::fs::create_dir_all(harness.join("src/bin")).unwrap();
    std::fs::write(
        harness.join("Cargo.toml"),
        format!(
            "# Written by benches/scaling.rs.\n[package]\nname = \"symdyn-scaling-harness\"\n\
             version = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n[workspace]\n\n\
             [dependencies]\nsymdyn-runtime = {{ path = {:?} }}\n\n[profile.release]\nopt-level = 3\n",
            root().join("runtime").display().to_string()
        ),
    )
    .unwrap();
    std::fs::write(harness.join("src/lib.rs"), "").unwrap();

    let mut rows = Vec::new();
    for shape in [Shape::Chain, Shape::Tree] {
        for &n in ns {
            let name = format!("{}_{n}", shape.as_str());
            let robot = random_robot(shape, n, SEED);
            let urdf = work.join(format!("urdf/{name}.urdf"));
            std::fs::write(&urdf, &robot.urdf).unwrap();
            let model = Model::from_urdf_file(&urdf).unwrap();
            assert_eq!(model.dof(), n);
            let all_opts = Options {
                tips: vec![robot.tip.clone()],
                ..Options::default()
            };
            let (all, gen_all_s, peak_all_mb) = generate_timed(&model, &all_opts);
            let full = n <= FULL_UP_TO;
            let (compiled, gen_compiled_s) = if full {
                (all.clone(), gen_all_s)
            } else {
                let opts = Options {
                    skip: vec![Function::Christoffel, Function::CoriolisMatrix],
                    ..all_opts.clone()
                };
                let (g, s, _) = generate_timed(&model, &opts);
                (g, s)
            };
            let file = work.join(format!("gen/{name}.rs"));
            std::fs::write(&file, &compiled.source).unwrap();
            let compile_s = rustc_obj(&file, &work.join(format!("obj/{name}.o")));
            std::fs::write(
                harness.join(format!("src/bin/{name}.rs")),
                harness_main(&name, &file, &urdf, &robot.tip, full),
            )
            .unwrap();
            eprintln!(
                "{name}: generated in {gen_all_s:.2} s ({} lines, peak heap {peak_all_mb:.0} MB); \
                 compiled module {} lines in {compile_s:.1} s",
                all.source.lines().count(),
                compiled.source.lines().count()
            );
            rows.push(RobotRow {
                shape,
                n,
                gen_all_s,
                peak_all_mb,
                lines_all: all.source.lines().count(),
                gen_compiled_s,
                lines_compiled: compiled.source.lines().count(),
                full,
                compile_s,
                functions: all
                    .functions
                    .iter()
                    .map(|f| FnRow {
                        name: f.name.clone(),
                        ops: f.ops.total(),
                        statements: f.statements,
                        parts: f.parts,
                        times: None,
                    })
                    .collect(),
            });
        }
    }

    eprintln!("scaling: building the run-time harness (target/scaling/harness)");
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["build", "--release", "--quiet"])
        .current_dir(&harness)
        .env_remove("CARGO_TARGET_DIR")
        .status()
        .expect("cargo runs");
    assert!(status.success(), "harness build failed");
    for row in &mut rows {
        let name = format!("{}_{}", row.shape.as_str(), row.n);
        let out = Command::new(harness.join(format!("target/release/{name}")))
            .output()
            .expect("harness runs");
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        for line in String::from_utf8_lossy(&out.stdout).lines() {
            let v: Vec<&str> = line.split_whitespace().collect();
            if let [f, a, b] = v[..]
                && let Some(fr) = row.functions.iter_mut().find(|r| r.name == f)
            {
                fr.times = Some((a.parse().unwrap(), b.parse().unwrap()));
            }
        }
        eprintln!("{name}: run times measured");
    }

    // A quick run does not overwrite the committed results.
    let results = if full_study {
        root().join("benches/results")
    } else {
        work.join("results")
    };
    std::fs::create_dir_all(&results).unwrap();
    let mut r = String::from(
        "shape,n,generate_all_s,peak_heap_all_mb,lines_all,christoffel_coriolis_compiled,\
         generate_compiled_s,lines_compiled,rustc_compile_s\n",
    );
    let mut f =
        String::from("shape,n,function,ops,statements,parts,generated_ns,generic_ns,speedup\n");
    for row in &rows {
        let _ = writeln!(
            r,
            "{},{},{:.3},{:.1},{},{},{:.3},{},{:.2}",
            row.shape.as_str(),
            row.n,
            row.gen_all_s,
            row.peak_all_mb,
            row.lines_all,
            row.full,
            row.gen_compiled_s,
            row.lines_compiled,
            row.compile_s
        );
        for fr in &row.functions {
            let (a, b, s) = match fr.times {
                Some((a, b)) => (
                    format!("{a:.1}"),
                    format!("{b:.1}"),
                    format!("{:.2}", b / a),
                ),
                None => (String::new(), String::new(), String::new()),
            };
            let _ = writeln!(
                f,
                "{},{},{},{},{},{},{a},{b},{s}",
                row.shape.as_str(),
                row.n,
                fr.name,
                fr.ops,
                fr.statements,
                fr.parts
            );
        }
    }
    std::fs::write(results.join("scaling_robots.csv"), &r).unwrap();
    std::fs::write(results.join("scaling_functions.csv"), &f).unwrap();
    print!("{r}\n{f}");
    scaling_plots::plot_all(&rows, &results);
    eprintln!("scaling: results in {}", results.display());
}
