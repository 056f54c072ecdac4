//! The ODE face of a model, and how Co-Simulation steps it to exactly each communication
//! point: by an explicit Runge–Kutta integrator of order 8 with embedded error estimators of
//! orders 5 and 3 (DOP853), or, for a model that is linear at its parameters, by the exact step
//! of [`crate::lti`].
//!
//! Method and coefficients: E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//! Equations I*, 2nd ed., Springer 1993, section II.10 (the tableau of their code DOP853).
//! Error norm and step-size rule as described there: a weighted RMS norm of the two estimates,
//! step factor 0.9·err^(-1/8) bounded to [0.2, 10].

use crate::logging::Num;
pub use crate::lti::Affine;
use crate::lti::StepCache;
use crate::model::{Experiment, Model, ModelError};

/// A model whose dynamics are an ODE x' = f(t, x), with its inputs and parameters held.
///
/// It is written once, here, and the framework derives the rest: Co-Simulation integrates it
/// to exactly each communication point with DOP853, or steps it exactly where it is linear
/// ([`Ode::affine`], [`step`]), and its FMU state carries the
/// integrator's memory ([`save_internal`], [`restore_internal`]); the model's `impl Model`
/// forwards to these helpers
/// ([`ode_model_methods!`](crate::ode_model_methods)). `derivatives` is a pure function of the arguments and the model,
/// callable without stepping, so Model Exchange serves it as it is: fmi2SetContinuousStates is
/// `set_state`, fmi2GetDerivatives is `derivatives` at the instance's time and state, and
/// fmi2GetDirectionalDerivative is [`Ode::derivatives_direction`] and
/// [`Ode::output_direction`].
///
/// Contract with the variable table: the table has one `decl::derivative` row per state, in
/// the order of the state vector, each pointing at the variable that holds its state, and the
/// model keeps the derivative fields current in [`Model::update_outputs`]. The rows'
/// ModelStructure dependencies must cover every non-zero partial derivative with its true
/// kind. `export_fmu!(M, ode = N)` gives the model unit tests of all of this ([`check_face`]).
pub trait Ode<const N: usize>: Model {
    /// The continuous state x.
    fn state(&self) -> [f64; N];
    fn set_state(&mut self, x: [f64; N]);
    /// dx/dt at time `t` and state `x`, with the model's current inputs and parameters.
    fn derivatives(&self, t: f64, x: &[f64; N]) -> [f64; N];
    /// The exact directional derivative of `derivatives` at (t, x): ∂f/∂(x, u, p) · seed, over
    /// the states, the Real inputs and the tunable Real parameters (analytic, no finite
    /// differences).
    fn derivatives_direction(&self, t: f64, x: &[f64; N], seed: &Seed<'_, N>) -> [f64; N];
    /// The exact directional derivative of the output with value reference `output` at (t, x),
    /// for the same seed; `output` is always one of the table's outputs.
    fn output_direction(&self, t: f64, x: &[f64; N], seed: &Seed<'_, N>, output: u32) -> f64;
    /// The model as dx/dt = A·x + c over the coming step (its inputs held), when it is linear
    /// time-invariant at its current parameters: Co-Simulation then steps it exactly
    /// ([`crate::lti`]) instead of integrating [`Ode::derivatives`] with DOP853. `None`, the
    /// default, for a nonlinear model.
    fn affine(&self) -> Option<Affine<N>> {
        None
    }
    /// The integrator memory the model keeps for Co-Simulation.
    fn solver(&self) -> &Solver;
    fn solver_mut(&mut self) -> &mut Solver;
}

/// A direction in the space of the knowns of a directional derivative: `x` over the states
/// (in state-vector order), and a component per input or tunable parameter, looked up by value
/// reference in the importer's arrays (0 for one not given). Made by the framework without
/// allocating; the importer's arrays may also hold the states' entries, which [`Seed::of`]
/// never meets (Real value references are unique).
#[derive(Clone, Copy, Debug)]
pub struct Seed<'a, const N: usize> {
    pub x: [f64; N],
    vrs: &'a [u32],
    values: &'a [f64],
}

impl<'a, const N: usize> Seed<'a, N> {
    pub fn new(x: [f64; N], vrs: &'a [u32], values: &'a [f64]) -> Self {
        Seed { x, vrs, values }
    }

    /// A seed over the states only.
    pub fn states(x: [f64; N]) -> Self {
        Seed { x, vrs: &[], values: &[] }
    }

    /// The seed's component along the input or parameter `vr`.
    pub fn of(&self, vr: u32) -> f64 {
        self.vrs.iter().zip(self.values).filter(|(&v, _)| v == vr).map(|(_, &s)| s).sum()
    }
}

/// Starts the integrator for an experiment (from [`Model::initialize`]): its tolerance, or the
/// DefaultExperiment's when it gives none.
pub fn start<M: Ode<N>, const N: usize>(model: &mut M, experiment: &Experiment) {
    *model.solver_mut() = Solver::start(experiment, M::DEFAULT_EXPERIMENT.tolerance);
}

/// [`Model::do_step`] of an ODE: from `t` to exactly `t + h`, by the exact step of
/// [`crate::lti`] where the model is linear ([`Ode::affine`], with `cache`), else by DOP853. All
/// or nothing: on failure the state and the integrator memory stay as they were.
pub fn step<M: Ode<N>, const N: usize>(model: &mut M, t: f64, h: f64, cache: &mut StepCache) -> Result<(), ModelError> {
    if let Some(affine) = model.affine() {
        let x = cache.step(&affine, &model.state(), h);
        if !x.iter().all(|v| v.is_finite()) {
            return Err(format!(
                "the exact step from t = {} by h = {} overflows floating point: use a smaller communication step",
                Num(t),
                Num(h)
            )
            .into());
        }
        model.set_state(x);
        return Ok(());
    }
    let mut x = model.state();
    let mut solver = *model.solver();
    solver.advance(|t, x| model.derivatives(t, x), t, &mut x, h)?;
    model.set_state(x);
    *model.solver_mut() = solver;
    Ok(())
}

/// [`Model::save_internal`] of an ODE: the integrator memory (the state itself is variables).
pub fn save_internal<M: Ode<N>, const N: usize>(model: &M, out: &mut Vec<f64>) {
    model.solver().save(out);
}

/// [`Model::restore_internal`] of an ODE.
pub fn restore_internal<M: Ode<N>, const N: usize>(model: &mut M, values: &[f64]) -> Result<(), ModelError> {
    *model.solver_mut() = Solver::restore(values)?;
    Ok(())
}

/// The four [`Model`] methods every ODE model forwards to this module ([`step`], twice,
/// [`save_internal`], [`restore_internal`]), and that its step is all or nothing, written once: invoke it inside the model's
/// `impl Model` block. `N` is inferred from the model's single `Ode<N>` impl.
#[macro_export]
macro_rules! ode_model_methods {
    () => {
        const STEP_IS_ALL_OR_NOTHING: bool = true;

        fn do_step(&mut self, t: f64, h: f64) -> ::core::result::Result<(), $crate::ModelError> {
            $crate::ode::step(self, t, h, &mut $crate::lti::StepCache::default())
        }

        fn do_step_cached(
            &mut self,
            t: f64,
            h: f64,
            cache: &mut $crate::lti::StepCache,
        ) -> ::core::result::Result<(), $crate::ModelError> {
            $crate::ode::step(self, t, h, cache)
        }

        fn save_internal(&self, out: &mut ::std::vec::Vec<f64>) {
            $crate::ode::save_internal(self, out);
        }

        fn restore_internal(&mut self, values: &[f64]) -> ::core::result::Result<(), $crate::ModelError> {
            $crate::ode::restore_internal(self, values)
        }
    };
}

/// Accuracy asked of [`Dop853::integrate`]: per component, the local error is kept below
/// `atol + rtol·|y|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    pub rtol: f64,
    pub atol: f64,
}

/// Step-size memory of the integrator between calls (part of a model's FMU state).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dop853 {
    /// The step size the error control suggests next; 0 when unknown.
    pub next_step: f64,
}

/// Counters of one call, for benchmarks and tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    pub accepted: u32,
    pub rejected: u32,
    pub evaluations: u32,
}

/// The integrator as a model holds it: the experiment's tolerance and the step-size memory,
/// with their FMU-state form. Angles and velocities get the same bound, relative and absolute.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Solver {
    tolerance: Option<Tolerance>,
    method: Dop853,
}

impl Solver {
    /// A solver for an experiment: its tolerance, or `default_rtol` when it gives none.
    pub fn start(experiment: &Experiment, default_rtol: f64) -> Solver {
        let rtol = experiment.tolerance.unwrap_or(default_rtol);
        Solver { tolerance: Some(Tolerance { rtol, atol: rtol }), method: Dop853::default() }
    }

    /// Integrates `y' = f(t, y)` over [t, t + h]. On failure `y` and the solver are left as
    /// they were: a failed step changes nothing.
    pub fn advance<const N: usize>(
        &mut self,
        f: impl FnMut(f64, &[f64; N]) -> [f64; N],
        t: f64,
        y: &mut [f64; N],
        h: f64,
    ) -> Result<Stats, ModelError> {
        let tolerance = self.tolerance.ok_or("the model was not initialized")?;
        let mut trial = *y;
        let stats = self.method.integrate(f, t, &mut trial, t + h, tolerance).map_err(ModelError)?;
        *y = trial;
        Ok(stats)
    }

    /// Appends the three values of the FMU state: next step, rtol, atol (0, 0 before start).
    pub fn save(&self, out: &mut Vec<f64>) {
        let tol = self.tolerance.unwrap_or(Tolerance { rtol: 0.0, atol: 0.0 });
        out.extend([self.method.next_step, tol.rtol, tol.atol]);
    }

    pub fn restore(values: &[f64]) -> Result<Solver, ModelError> {
        let &[next_step, rtol, atol] = values else {
            return Err(format!("expected 3 integrator values, found {}", values.len()).into());
        };
        // As `start` makes them: no tolerance yet (0, 0), or one in (0, 1) for both.
        let valid = |x: f64| x.is_finite() && x >= 0.0;
        let tolerance_ok = (rtol == 0.0 && atol == 0.0) || (rtol > 0.0 && rtol < 1.0 && atol == rtol);
        if !(valid(next_step) && tolerance_ok) {
            return Err("invalid integrator state".into());
        }
        let tolerance = (rtol > 0.0).then_some(Tolerance { rtol, atol });
        Ok(Solver { tolerance, method: Dop853 { next_step } })
    }
}

/// err^(-1/8) for err > 0, by three square roots: IEEE 754 rounds sqrt correctly, so it is the
/// same on every platform (as libm's pow is), and a fraction of pow's cost.
fn inverse_eighth_root(err: f64) -> f64 {
    1.0 / err.sqrt().sqrt().sqrt()
}

/// Most attempts one call may make before it gives up (a step-size collapse).
const MAX_ATTEMPTS: u32 = 100_000;

/// After this many attempts, a call that could not reach its end within [`MAX_ATTEMPTS`] even
/// with steps [`GROWTH_ALLOWANCE`] times the largest accepted so far gives up at once, instead
/// of spending the whole budget on an interval it cannot cover (an absurd step size, say).
const PROJECTION_AFTER: u32 = 1_000;
const GROWTH_ALLOWANCE: f64 = 100.0;

impl Dop853 {
    /// Integrates `y' = f(t, y)` from `t0` to exactly `t1` (> `t0`), in place.
    pub fn integrate<const N: usize>(
        &mut self,
        mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
        t0: f64,
        y: &mut [f64; N],
        t1: f64,
        tol: Tolerance,
    ) -> Result<Stats, String> {
        let mut stats = Stats::default();
        let mut diverging = false;
        let mut largest_step = 0.0f64;
        let mut t = t0;
        let mut h = if self.next_step > 0.0 { self.next_step } else { t1 - t0 };
        let mut k = [[0.0; N]; 12];
        k[0] = f(t, y);
        stats.evaluations += 1;
        while t < t1 {
            let attempts = stats.accepted + stats.rejected;
            if attempts >= MAX_ATTEMPTS {
                return Err(format!("the integrator made {MAX_ATTEMPTS} attempts without reaching t = {}", Num(t1)));
            }
            if attempts >= PROJECTION_AFTER
                && t1 - t > GROWTH_ALLOWANCE * largest_step.max(h) * f64::from(MAX_ATTEMPTS - attempts)
            {
                return Err(format!(
                    "the step to t = {} needs far more than {MAX_ATTEMPTS} integrator steps at the step size \
                     the solution allows ({} at t = {}): use a smaller communication step",
                    Num(t1),
                    Num(largest_step.max(h)),
                    Num(t)
                ));
            }
            let remaining = t1 - t;
            let last = h >= remaining;
            let step = if last { remaining } else { h };
            for i in 1..12 {
                let mut yi = *y;
                for (j, kj) in k.iter().enumerate().take(i) {
                    let a = A[i][j];
                    if a != 0.0 {
                        for n in 0..N {
                            yi[n] += step * a * kj[n];
                        }
                    }
                }
                k[i] = f(t + C[i] * step, &yi);
            }
            stats.evaluations += 11;
            let mut y_new = *y;
            let (mut e5, mut e3) = (0.0, 0.0);
            for n in 0..N {
                let (mut incr, mut err5, mut err3) = (0.0, 0.0, 0.0);
                for i in 0..12 {
                    incr += B[i] * k[i][n];
                    err5 += E5[i] * k[i][n];
                    err3 += E3[i] * k[i][n];
                }
                y_new[n] += step * incr;
                let scale = tol.atol + tol.rtol * y[n].abs().max(y_new[n].abs());
                e5 += (err5 / scale).powi(2);
                e3 += (err3 / scale).powi(2);
            }
            let denom = e5 + 0.01 * e3;
            let err = if denom > 0.0 { step * e5 / (denom * N as f64).sqrt() } else { 0.0 };
            if !err.is_finite() || y_new.iter().any(|v| !v.is_finite()) {
                // A non-finite trial is treated as a rejection with the strongest reduction.
                h = step * 0.2;
                stats.rejected += 1;
                diverging = true;
            } else if err <= 1.0 {
                let factor = if err == 0.0 { 10.0 } else { (0.9 * inverse_eighth_root(err)).min(10.0) };
                let suggestion = step * factor;
                // A step shortened to land on t1 says little about the natural step size.
                h = if last { suggestion.max(h) } else { suggestion };
                t = if last { t1 } else { t + step };
                *y = y_new;
                stats.accepted += 1;
                largest_step = largest_step.max(step);
                if t < t1 {
                    k[0] = f(t, y);
                    stats.evaluations += 1;
                }
            } else {
                h = step * (0.9 * inverse_eighth_root(err)).max(0.2);
                stats.rejected += 1;
            }
            if h <= 16.0 * f64::EPSILON * t.abs().max(1e-3) {
                let largest = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                return Err(if diverging || largest > 1e100 {
                    format!(
                        "the solution diverges at t = {} (largest state magnitude {largest:e}): the system is unstable",
                        Num(t)
                    )
                } else {
                    format!("the step size collapsed to {h:e} at t = {} (the solution is not smooth)", Num(t))
                });
            }
        }
        self.next_step = h;
        Ok(stats)
    }
}

// The DOP853 tableau (Hairer, Nørsett & Wanner, as above), rounded to the nearest f64: nodes C,
// stage matrix A, weights B of the 8th-order solution, and the error estimators E5 and E3.
#[rustfmt::skip] // the tableau: one row per stage
const C: [f64; 12] = [0.0, 0.05260015195876773, 0.0789002279381516, 0.1183503419072274, 0.2816496580927726, 0.3333333333333333, 0.25, 0.3076923076923077, 0.6512820512820513, 0.6, 0.8571428571428571, 1.0];
#[rustfmt::skip]
const A: [[f64; 12]; 12] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.05260015195876773, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0197250569845379, 0.0591751709536137, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.02958758547680685, 0.0, 0.08876275643042054, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.03709200011850479, 0.0, 0.0, 0.17038392571223998, 0.10726203044637328, -0.015319437748624402, 0.008273789163814023, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.6241109587160757, 0.0, 0.0, -3.3608926294469414, -0.868219346841726, 27.59209969944671, 20.154067550477894, -43.48988418106996, 0.0, 0.0, 0.0, 0.0],
    [0.47766253643826434, 0.0, 0.0, -2.4881146199716677, -0.590290826836843, 21.230051448181193, 15.279233632882423, -33.28821096898486, -0.020331201708508627, 0.0, 0.0, 0.0],
    [-0.9371424300859873, 0.0, 0.0, 5.186372428844064, 1.0914373489967295, -8.149787010746927, -18.52006565999696, 22.739487099350505, 2.4936055526796523, -3.0467644718982196, 0.0, 0.0],
    [2.273310147516538, 0.0, 0.0, -10.53449546673725, -2.0008720582248625, -17.9589318631188, 27.94888452941996, -2.8589982771350235, -8.87285693353063, 12.360567175794303, 0.6433927460157636, 0.0],
];
#[rustfmt::skip]
const B: [f64; 12] = [0.054293734116568765, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, 0.3111643669578199, -0.1521609496625161, 0.20136540080403034, 0.04471061572777259];
#[rustfmt::skip]
const E3: [f64; 12] = [-0.18980075407240762, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, -0.4226823213237919, -0.1521609496625161, 0.20136540080403034, 0.02265179219836082];
#[rustfmt::skip]
const E5: [f64; 12] = [0.01312004499419488, 0.0, 0.0, 0.0, 0.0, -1.2251564463762044, -0.4957589496572502, 1.6643771824549864, -0.35032884874997366, 0.3341791187130175, 0.08192320648511571, -0.022355307863886294];

/// The checks of an Ode face against its variable table, for the unit tests `export_fmu!(M,
/// ode = N)` gives the model crate:
/// 1. the table's derivative rows are N, their states are the state vector in order, and the
///    derivative fields hold `derivatives` after `update_outputs`;
/// 2. every column of the directional derivative (states, Real inputs, tunable parameters;
///    derivatives and outputs) agrees with central finite differences of the model itself;
/// 3. ModelStructure is exact: every partial derivative that is non-zero somewhere is
///    declared, and one declared `constant`, `fixed` or `tunable` does not change with the
///    states and inputs (`constant` and `fixed` also not with the tunable parameters).
///
/// It probes pseudo-random points around the table's start values (states and inputs in
/// [−1, 1], tunable parameters raised by up to 50 %), so it needs no model-specific data.
pub fn check_face<M: Ode<N>, const N: usize>() -> Result<(), String> {
    use crate::variables::{Causality, Dependency, Variability};
    let table = M::variables();
    let real = <f64 as crate::variables::Scalar>::field::<M>;
    let row = |vr: u32| table.iter().find(|v| v.vr == vr && v.is_real()).expect("checked table");
    let derivatives: Vec<&crate::Variable<M>> = table.iter().filter(|v| v.derivative_of.is_some()).collect();
    if derivatives.len() != N {
        return Err(format!("the table has {} derivative rows; the Ode face has {N} states", derivatives.len()));
    }
    let inputs: Vec<u32> =
        table.iter().filter(|v| v.causality == Causality::Input && v.is_real()).map(|v| v.vr).collect();
    let tunables: Vec<u32> = table
        .iter()
        .filter(|v| v.causality == Causality::Parameter && v.variability == Variability::Tunable && v.is_real())
        .map(|v| v.vr)
        .collect();
    let outputs: Vec<u32> = table.iter().filter(|v| v.causality == Causality::Output).map(|v| v.vr).collect();

    let mut base = crate::instance::Core::<M>::fresh().model;
    base.initialize(&Experiment { start_time: 0.0, tolerance: None }).map_err(|e| e.0)?;
    // A small deterministic generator (xorshift), so that failures reproduce.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };

    // 1. The state vector and the derivative rows.
    let mut m = base.clone();
    let x: [f64; N] = std::array::from_fn(|_| uniform());
    m.set_state(x);
    m.update_outputs();
    let dx = m.derivatives(0.0, &x);
    for (i, d) in derivatives.iter().enumerate() {
        let state = row(d.derivative_of.expect("a derivative row"));
        let state_field = real(state).expect("a Real state");
        let der_field = real(d).expect("a Real derivative");
        if state_field.read(&m) != x[i] {
            return Err(format!("{} is not state {i} of the Ode face", state.name));
        }
        if der_field.read(&m) != dx[i] {
            return Err(format!(
                "{} = {} after update_outputs, derivatives gives {}",
                d.name,
                der_field.read(&m),
                dx[i]
            ));
        }
    }

    // The Jacobian at a point: rows derivatives ++ outputs, columns states ++ inputs ++ tunables.
    let knowns: Vec<Option<u32>> =
        (0..N).map(|_| None).chain(inputs.iter().chain(&tunables).map(|&vr| Some(vr))).collect();
    let evaluate = |m: &M| -> Vec<f64> {
        let mut m = m.clone();
        m.update_outputs();
        let mut y = m.derivatives(0.0, &m.state()).to_vec();
        y.extend(outputs.iter().map(|&vr| real(row(vr)).expect("Real output").read(&m)));
        y
    };
    let jacobian = |m: &M| -> Vec<Vec<f64>> {
        knowns
            .iter()
            .enumerate()
            .map(|(k, known)| {
                let mut sx = [0.0; N];
                let (vrs, values): (Vec<u32>, Vec<f64>) = match known {
                    None => {
                        sx[k] = 1.0;
                        (vec![], vec![])
                    }
                    Some(vr) => (vec![*vr], vec![1.0]),
                };
                let seed = Seed::new(sx, &vrs, &values);
                let x = m.state();
                let mut column = m.derivatives_direction(0.0, &x, &seed).to_vec();
                column.extend(outputs.iter().map(|&vr| m.output_direction(0.0, &x, &seed, vr)));
                column
            })
            .collect()
    };
    let name_of_unknown = |i: usize| if i < N { derivatives[i].name } else { row(outputs[i - N]).name };
    let name_of_known = |k: usize| match knowns[k] {
        None => row(derivatives[k].derivative_of.expect("derivative")).name,
        Some(vr) => row(vr).name,
    };

    // One raise of the tunable parameters, the same for every raised point.
    let raise: Vec<f64> = tunables.iter().map(|_| 1.25 + 0.25 * uniform()).collect();
    let mut points = Vec::new();
    for p in 0..6 {
        let mut m = base.clone();
        m.set_state(std::array::from_fn(|_| uniform()));
        for &vr in &inputs {
            real(row(vr)).expect("Real").write(&mut m, uniform());
        }
        // Half of the points with the tunable parameters raised (e.g. gravity switched on).
        if p % 2 == 1 {
            for (&vr, factor) in tunables.iter().zip(&raise) {
                let field = real(row(vr)).expect("Real");
                let v = field.read(&m);
                field.write(&mut m, v * factor + 0.1);
            }
        }
        points.push((p % 2 == 1, m));
    }

    // 2. Against central differences of the model itself.
    for (_, m) in &points {
        let j = jacobian(m);
        for (k, known) in knowns.iter().enumerate() {
            let value = |m: &M| match known {
                None => m.state()[k],
                Some(vr) => real(row(*vr)).expect("Real").read(m),
            };
            let nudge = |m: &M, by: f64| {
                let mut m = m.clone();
                match known {
                    None => {
                        let mut x = m.state();
                        x[k] += by;
                        m.set_state(x);
                    }
                    Some(vr) => {
                        let v = value(&m);
                        real(row(*vr)).expect("Real").write(&mut m, v + by)
                    }
                }
                m
            };
            // Five-point central differences (order 4) with a step of 1e-3: truncation
            // (h⁴·f⁽⁵⁾) stays near 1e-10 for derivatives up to ~10⁴; rounding is ε·|f|/h times
            // the stencil's weights (18/12), which the test allows for: the stiff n-link arms
            // have accelerations |f| of 10⁵ rad/s² at the probed points.
            let h = 1e-3 * value(m).abs().max(1.0);
            let (up2, up, down, down2) = (
                evaluate(&nudge(m, 2.0 * h)),
                evaluate(&nudge(m, h)),
                evaluate(&nudge(m, -h)),
                evaluate(&nudge(m, -2.0 * h)),
            );
            for i in 0..j[k].len() {
                let fd = (-up2[i] + 8.0 * up[i] - 8.0 * down[i] + down2[i]) / (12.0 * h);
                let size = [up2[i], up[i], down[i], down2[i]].iter().fold(0.0f64, |a, f| a.max(f.abs()));
                let rounding = 16.0 * f64::EPSILON * size / h;
                let scale = fd.abs().max(j[k][i].abs()).max(1.0);
                if (fd - j[k][i]).abs() > 1e-7 * scale + rounding {
                    return Err(format!(
                        "d {} / d {}: the face gives {}, central differences {fd}",
                        name_of_unknown(i),
                        name_of_known(k),
                        j[k][i]
                    ));
                }
            }
        }
    }

    // 3. The declared structure.
    let jacobians: Vec<(bool, Vec<Vec<f64>>)> = points.iter().map(|(raised, m)| (*raised, jacobian(m))).collect();
    let declaration = |i: usize| if i < N { derivatives[i] } else { row(outputs[i - N]) };
    for i in 0..N + outputs.len() {
        let unknown = declaration(i);
        for (k, known) in knowns.iter().enumerate() {
            if matches!(known, Some(vr) if tunables.contains(vr)) {
                continue; // parameters are not ModelStructure knowns
            }
            let known_vr = match known {
                None => derivatives[k].derivative_of.expect("derivative"),
                Some(vr) => *vr,
            };
            let entries: Vec<(bool, f64)> = jacobians.iter().map(|(raised, j)| (*raised, j[k][i])).collect();
            match unknown.dependency_on(known_vr) {
                None if entries.iter().any(|(_, e)| *e != 0.0) => {
                    return Err(format!("{} depends on {} but does not declare it", unknown.name, name_of_known(k)))
                }
                None | Some(Dependency::Dependent) => {}
                Some(kind) => {
                    let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0);
                    let group = |raised: bool| entries.iter().filter(move |(r, _)| *r == raised).map(|(_, e)| *e);
                    for raised in [false, true] {
                        let first = group(raised).next().unwrap_or(0.0);
                        if group(raised).any(|e| !same(e, first)) {
                            return Err(format!(
                                "d {} / d {} is declared {} but changes with the states or inputs",
                                unknown.name,
                                name_of_known(k),
                                kind.name()
                            ));
                        }
                    }
                    let (a, b) = (group(false).next().unwrap_or(0.0), group(true).next().unwrap_or(0.0));
                    if kind != Dependency::Tunable && !same(a, b) {
                        return Err(format!(
                            "d {} / d {} is declared {} but changes with the tunable parameters",
                            unknown.name,
                            name_of_known(k),
                            kind.name()
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::disallowed_methods)] // std's libm: exact solutions independent of the solver's libm
mod tests {
    use super::*;

    const TIGHT: Tolerance = Tolerance { rtol: 1e-12, atol: 1e-12 };

    #[test]
    fn harmonic_oscillator_matches_closed_form() {
        // y'' = -w² y, y(0) = 1, y'(0) = 0  →  y = cos wt.
        let w = 117.0;
        let mut y = [1.0, 0.0];
        let mut ode = Dop853::default();
        let h = 1e-3;
        for k in 0..2000 {
            let t = k as f64 * h;
            ode.integrate(|_, y| [y[1], -w * w * y[0]], t, &mut y, t + h, TIGHT).unwrap();
            let exact = (w * (t + h)).cos();
            assert!((y[0] - exact).abs() < 1e-9, "at t = {}: {} vs {exact}", t + h, y[0]);
        }
    }

    #[test]
    fn lands_exactly_on_the_end_point_for_odd_steps() {
        let mut y = [0.0];
        let mut ode = Dop853::default();
        let mut t = 0.0;
        for h in [0.3, 1e-4, 0.0123, 2.5] {
            let mut latest = f64::NEG_INFINITY;
            ode.integrate(
                |s, _| {
                    latest = latest.max(s);
                    [1.0]
                },
                t,
                &mut y,
                t + h,
                TIGHT,
            )
            .unwrap();
            t += h;
            assert_eq!(latest, t, "the last stage is evaluated at t1 itself");
            assert!((y[0] - t).abs() <= 1e-15 * t, "integrating 1 must give t: {} vs {t}", y[0]);
        }
    }

    #[test]
    fn exponential_growth_with_many_steps() {
        let mut y = [1.0];
        let stats = Dop853::default().integrate(|_, y| [y[0]], 0.0, &mut y, 10.0, TIGHT).unwrap();
        assert!(stats.accepted > 5);
        assert!(((y[0] - 10f64.exp()) / 10f64.exp()).abs() < 1e-10);
    }

    #[test]
    fn solver_state_round_trip_and_rejection() {
        let mut s = Solver::start(&Experiment { start_time: 0.0, tolerance: Some(1e-9) }, 1e-10);
        let mut y = [1.0];
        s.advance(|_, y| [-y[0]], 0.0, &mut y, 0.5).unwrap();
        let mut v = Vec::new();
        s.save(&mut v);
        assert_eq!(Solver::restore(&v).unwrap(), s);
        assert_eq!(Solver::restore(&[0.0, 0.0, 0.0]).unwrap(), Solver::default());
        assert!(Solver::restore(&v[..2]).is_err());
        assert!(Solver::restore(&[f64::NAN, 1e-9, 1e-9]).is_err());
        assert!(Solver::restore(&[1e-3, 1e-9, 0.0]).is_err());
        assert!(Solver::default().advance(|_, y| [y[0]], 0.0, &mut y, 1.0).is_err(), "not started");
        // A failed step leaves state and solver untouched.
        let (before, y_before) = (s, y);
        assert!(s.advance(|_, y| [y[0] * y[0] * 1e3], 0.5, &mut y, 10.0).is_err());
        assert_eq!((s, y), (before, y_before));
    }

    #[test]
    fn an_absurd_interval_fails_fast_with_the_reason() {
        // A stiff-ish oscillator over 4e240 s: hopeless within the attempt budget.
        let mut y = [1.0, 0.0];
        let mut ode = Dop853::default();
        let e = ode.integrate(|_, y| [y[1], -1e4 * y[0]], 0.0, &mut y, 4e240, TIGHT).map(|_| ()).unwrap_err();
        assert!(e.contains("smaller communication step") && e.contains("4e240"), "{e}");
        // A long but feasible interval still succeeds (many steps, well inside the budget).
        let mut y = [1.0, 0.0];
        let stats = Dop853::default().integrate(|_, y| [y[1], -y[0]], 0.0, &mut y, 2000.0, TIGHT).unwrap();
        assert!(stats.accepted > PROJECTION_AFTER, "{stats:?}");
        assert!((y[0] - 2000f64.cos()).abs() < 1e-6, "{}", y[0]);
    }

    #[test]
    fn blow_up_is_an_error_not_a_hang() {
        // y' = y², y(0) = 1 leaves every bound at t = 1.
        let mut y = [1.0];
        let r = Dop853::default().integrate(|_, y| [y[0] * y[0]], 0.0, &mut y, 2.0, TIGHT);
        let e = r.unwrap_err();
        assert!(e.contains("collapsed"), "{e}");
        // An unstable linear system overflows instead: reported as divergence.
        let mut y = [1.0];
        let e = Dop853::default().integrate(|_, y| [50.0 * y[0]], 0.0, &mut y, 20.0, TIGHT).unwrap_err();
        assert!(e.contains("diverges"), "{e}");
    }
}
