#!/usr/bin/env bash
# The derivatives' cost ratios (∂ID / ID, ∂FD / FD) under compiler flags, with
# the code size of each function: the experiment behind "Compiler flags and
# batches" in BENCHMARKS.md.
#
#   scripts/derivative_ratios.sh [ROBOT...]      default: panda ur5e
#
# For each robot it emits the module (`symdyn generate --derivatives
# --lanes 4`), compiles it in a throwaway crate with every function behind an
# `#[inline(never)]` wrapper, once per flag set (none; `-C
# target-cpu=x86-64-v3`, i.e. AVX2 and FMA; `-C no-vectorize-slp`), and
# prints per call the minimum over 301 rounds of 1280 calls (the host is a
# shared VM: minima are stabler than means) of ID, ∂ID, FD, ∂FD, then ID and
# ∂ID once more next to the 4-lane batch versions per configuration. Code
# sizes are `nm -S` summed over each function's parts. Takes ~5 minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
robots=("$@")
[ ${#robots[@]} -gt 0 ] || robots=(panda ur5e)
cargo build --release -q -p symdyn
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/src/bin"
cat > "$tmp/Cargo.toml" <<'EOF'
[package]
name = "ratios"
version = "0.1.0"
edition = "2021"
[workspace]
[profile.release]
codegen-units = 1
EOF
cat > "$tmp/src/common.rs" <<'EOF'
#[allow(dead_code, clippy::all)]
pub mod m {
    include!(env!("RATIOS_MODULE"));
}
pub use m::DOF;
pub type X = [f64; DOF];

/// 64 pseudo-random states (fixed seed): q in ±2 rad, q̇, q̈/τ in ±1.
pub fn states() -> Vec<(X, X, X)> {
    let mut s: u64 = 12345;
    let mut r = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s as f64 / u64::MAX as f64) * 2.0 - 1.0
    };
    (0..64)
        .map(|_| {
            let mut x = ([0.0; DOF], [0.0; DOF], [0.0; DOF]);
            for i in 0..DOF {
                x.0[i] = 2.0 * r();
                x.1[i] = r();
                x.2[i] = r();
            }
            x
        })
        .collect()
}

/// Minimum over 301 rounds of the mean ns per call of `f` over `n` inputs × 20.
pub fn min_ns(n: usize, mut f: impl FnMut()) -> f64 {
    (0..301)
        .map(|_| {
            let t = std::time::Instant::now();
            for _ in 0..20 {
                f();
            }
            t.elapsed().as_nanos() as f64 / (20 * n) as f64
        })
        .fold(f64::MAX, f64::min)
}
EOF
cat > "$tmp/src/main.rs" <<'EOF'
mod common;
use common::*;
use std::hint::black_box;
#[inline(never)]
pub fn id(q: &X, qd: &X, a: &X) -> X { m::inverse_dynamics(q, qd, a) }
#[inline(never)]
pub fn did(q: &X, qd: &X, a: &X) -> ([X; DOF], [X; DOF]) { m::inverse_dynamics_derivatives(q, qd, a) }
#[inline(never)]
pub fn fd(q: &X, qd: &X, t: &X) -> X { m::forward_dynamics(q, qd, t) }
#[inline(never)]
pub fn dfd(q: &X, qd: &X, t: &X) -> ([X; DOF], [X; DOF], [X; DOF]) { m::forward_dynamics_derivatives(q, qd, t) }
fn main() {
    let xs = states();
    let n = xs.len();
    let (mut t_id, mut t_did, mut t_fd, mut t_dfd) = (f64::MAX, f64::MAX, f64::MAX, f64::MAX);
    // Interleaved, so that a noisy stretch of the host hits all four alike.
    for _ in 0..3 {
        t_id = t_id.min(min_ns(n, || for x in &xs { black_box(id(black_box(&x.0), &x.1, &x.2)); }));
        t_did = t_did.min(min_ns(n, || for x in &xs { black_box(did(black_box(&x.0), &x.1, &x.2)); }));
        t_fd = t_fd.min(min_ns(n, || for x in &xs { black_box(fd(black_box(&x.0), &x.1, &x.2)); }));
        t_dfd = t_dfd.min(min_ns(n, || for x in &xs { black_box(dfd(black_box(&x.0), &x.1, &x.2)); }));
    }
    println!("ID {t_id:.1} ns, ∂ID {t_did:.1} ns ({:.2}×); FD {t_fd:.1} ns, ∂FD {t_dfd:.1} ns ({:.2}×)", t_did / t_id, t_dfd / t_fd);
}
EOF
cat > "$tmp/src/bin/batch.rs" <<'EOF'
#[path = "../common.rs"]
mod common;
use common::*;
use m::batch::LANES;
use std::hint::black_box;
type B = [[f64; LANES]; DOF];
#[inline(never)]
pub fn id(q: &B, qd: &B, a: &B) -> B { m::batch::inverse_dynamics(q, qd, a) }
#[inline(never)]
pub fn did(q: &B, qd: &B, a: &B) -> ([B; DOF], [B; DOF]) { m::batch::inverse_dynamics_derivatives(q, qd, a) }
fn main() {
    let xs = states();
    let packed: Vec<(B, B, B)> = xs
        .chunks(LANES)
        .map(|c| {
            let mut p = ([[0.0; LANES]; DOF], [[0.0; LANES]; DOF], [[0.0; LANES]; DOF]);
            for (k, x) in c.iter().enumerate() {
                for i in 0..DOF {
                    (p.0[i][k], p.1[i][k], p.2[i][k]) = (x.0[i], x.1[i], x.2[i]);
                }
            }
            p
        })
        .collect();
    let n = xs.len();
    let (mut t_id, mut t_did) = (f64::MAX, f64::MAX);
    for _ in 0..3 {
        t_id = t_id.min(min_ns(n, || for x in &packed { black_box(id(black_box(&x.0), &x.1, &x.2)); }));
        t_did = t_did.min(min_ns(n, || for x in &packed { black_box(did(black_box(&x.0), &x.1, &x.2)); }));
    }
    println!("{LANES}-lane batch, per configuration: ID {t_id:.1} ns, ∂ID {t_did:.1} ns ({:.2}×)", t_did / t_id);
}
EOF
sizes() {
  nm -S -C "$1" | python3 -c '
import re, sys
tot = {}
for line in sys.stdin:
    p = line.split()
    if len(p) < 4:
        continue
    # A function and its parts, plus its #[inline(never)] wrapper (into
    # which a small function is inlined whole).
    wrapper = {"id": "ID", "did": "∂ID", "fd": "FD", "dfd": "∂FD"}
    names = {"inverse_dynamics": "ID", "inverse_dynamics_derivatives": "∂ID",
             "forward_dynamics": "FD", "forward_dynamics_derivatives": "∂FD"}
    m = re.match(r"ratios::(\w+)$", p[3])
    f = wrapper.get(m.group(1)) if m else None
    m = re.match(r"ratios::(?:common::)?m::(\w+?)(?:_part\d+)?$", p[3])
    f = f or (names.get(m.group(1)) if m else None)
    if f:
        tot[f] = tot.get(f, 0) + int(p[1], 16)
print("code: " + ", ".join(f"{k} {tot[k] / 1024:.1f} KiB" for k in ("ID", "∂ID", "FD", "∂FD") if k in tot))'
}
for robot in "${robots[@]}"; do
  target/release/symdyn generate --robot "$robot" --derivatives --lanes 4 -o "$tmp/$robot.rs" >/dev/null 2>&1
  for flags in "" "-C target-cpu=x86-64-v3" "-C no-vectorize-slp"; do
    (
      cd "$tmp"
      RATIOS_MODULE="$tmp/$robot.rs" RUSTFLAGS="$flags" CARGO_TARGET_DIR="$tmp/target" \
        cargo build --release -q 2>/dev/null
    )
    echo "$robot, RUSTFLAGS=\"$flags\""
    echo "  $("$tmp/target/release/ratios")"
    echo "  $("$tmp/target/release/batch")"
    echo "  $(sizes "$tmp/target/release/ratios")"
  done
done
