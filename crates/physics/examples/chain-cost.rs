//! The generic chain's cost per evaluation for n = 1..8 links: the state derivative (ABA), one
//! directional derivative (ABA on dual numbers), the whole Jacobian (5n directions), M(q) (CRBA),
//! and the growth exponent fitted over n = 2..8; FlexibleJointArm2's hand-expanded formulas
//! beside. Plain wall-clock medians of repeated batches:
//!
//!     cargo run --release -p physics --example chain-cost
use physics::chain::Chain;
use std::hint::black_box;
use std::time::Instant;

fn median_ns(mut f: impl FnMut()) -> f64 {
    let batch = 2000;
    let mut samples: Vec<f64> = (0..15)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..batch {
                f();
            }
            t.elapsed().as_nanos() as f64 / batch as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// The least-squares slope of log(cost) against log(n).
fn exponent(ns: &[usize], costs: &[f64]) -> f64 {
    let xs: Vec<f64> = ns.iter().map(|&n| libm::log(n as f64)).collect();
    let ys: Vec<f64> = costs.iter().map(|&c| libm::log(c)).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / xs.len() as f64, ys.iter().sum::<f64>() / ys.len() as f64);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}

fn main() {
    println!("| n | derivatives (ABA) | one directional derivative | full Jacobian (5n directions) | M(q) (CRBA) |");
    println!("|---|---|---|---|---|");
    let ns: Vec<usize> = (1..=8).collect();
    let mut rows = Vec::new();
    for &n in &ns {
        let chain = Chain::uniform(n);
        let y: Vec<f64> = (0..4 * n).map(|k| 0.1 * k as f64 - 0.7).collect();
        let u: Vec<f64> = (0..n).map(|k| 0.2 * k as f64).collect();
        let mut out = vec![0.0; 4 * n];
        let d = median_ns(|| chain.derivatives(black_box(&y), black_box(&u), &mut out));
        let dy: Vec<f64> = (0..4 * n).map(|k| if k % 3 == 0 { 1.0 } else { 0.0 }).collect();
        let du = vec![0.5; n];
        let (mut value, mut tangent) = (vec![0.0; 4 * n], vec![0.0; 4 * n]);
        let dd = median_ns(|| chain.directional(black_box(&y), &u, black_box(&dy), &du, &mut value, &mut tangent));
        let jac = median_ns(|| {
            for col in 0..5 * n {
                let mut ey = vec![0.0; 4 * n];
                let mut eu = vec![0.0; n];
                if col < 4 * n {
                    ey[col] = 1.0
                } else {
                    eu[col - 4 * n] = 1.0
                }
                chain.directional(black_box(&y), &u, &ey, &eu, &mut value, &mut tangent);
            }
        });
        let mut m = vec![0.0; n * n];
        let crba = median_ns(|| chain.mass_matrix(black_box(&y[..n]), &mut m));
        println!("| {n} | {d:.0} ns | {dd:.0} ns | {jac:.0} ns | {crba:.0} ns |");
        rows.push([d, dd, jac, crba]);
    }
    // beside FlexibleJointArm2's hand-expanded formulas, at the same state
    let arm2 = physics::arm2::ArmParams::DEFAULT;
    let y8 = [-0.7, -0.6, -0.5, -0.4, -0.3, -0.2, -0.1, 0.0];
    let u2 = nalgebra::Vector2::new(0.0, 0.2);
    let hand = median_ns(|| {
        black_box(arm2.derivatives(black_box(&y8), &u2));
    });
    let hand_jac = median_ns(|| {
        black_box(arm2.jacobian(black_box(&y8), &u2));
    });
    println!("\nFlexibleJointArm2's formulas (n = 2): derivatives {hand:.0} ns, full Jacobian {hand_jac:.0} ns");
    let tail = &ns[1..];
    let col = |k: usize| rows[1..].iter().map(|r| r[k]).collect::<Vec<f64>>();
    println!(
        "\ngrowth exponent over n = 2..8 (cost ∝ n^p): derivatives p = {:.2}, directional p = {:.2}, full Jacobian p = {:.2}, M(q) p = {:.2}",
        exponent(tail, &col(0)),
        exponent(tail, &col(1)),
        exponent(tail, &col(2)),
        exponent(tail, &col(3))
    );
}
