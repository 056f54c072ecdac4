//! The shadow-model driver of FMI 2.0 Model Exchange: random ME call sequences on up to four
//! ME instances of the FMUs that serve it (the plants), each shadowed by what FMI 2.0.4 §3.2.3
//! (`standard_allows_me`) and the framework's documented design make it answer. The test suite
//! runs it from a seeded PRNG (tests/me_fuzz.rs), the cargo-fuzz target `fmi2_me` from the
//! fuzzer's input (fuzz/src/fmi2_me.rs).
//!
//! Invariants: no crash; every status is fmi2OK or fmi2Error and the one the shadow predicts
//! (where the arguments decide it); every fmi2Error comes with a logStatusError message naming
//! the function, fmi2OK with no message; after an fmi2Error the instance is in the error state;
//! the phase and the time read back from a serialized FMU state are the shadow's; FMU states
//! restore the phase and time they were taken with; a serialized state deserializes and
//! serializes again to the same bytes; states, derivatives and outputs are finite while every
//! value the instance accepted was sane (|x| <= 1e3).

use std::collections::{BTreeSet, VecDeque};
use std::ptr::null_mut;

use super::choices::Choices;
use crate::prelude::*;
use fmu_framework::fmi2::ffi::*;
use Phase::*;

/// What the driver believes about one instance.
#[derive(Clone, Copy, PartialEq, Debug)]
struct Shadow {
    phase: Phase,
    time: f64,
    /// The start time of the experiment (fmi2SetupExperiment).
    start: f64,
    /// Every value accepted so far had |x| <= 1e3.
    sane: bool,
}

struct Subject {
    inst: Instance,
    shadow: Shadow,
    /// Live FMU states with the shadow at the time they were taken.
    states: Vec<(fmi2FMUstate, Shadow)>,
}

fn fresh() -> Shadow {
    Shadow { phase: Instantiated, time: 0.0, start: 0.0, sane: true }
}

/// The driver: its source of decisions, its instances, and what it found.
pub struct MeDriver<C: Choices> {
    pub choices: C,
    subjects: Vec<Subject>,
    /// Calls made, FMU states read back, and broken promises (at most 50 kept).
    pub calls: u64,
    pub checks: u64,
    pub violations: Vec<String>,
    /// The phases the instances were in after a call.
    pub phases_seen: BTreeSet<String>,
    /// The last calls made (at most 32), for a finding's report.
    pub trace: VecDeque<String>,
}

impl<C: Choices> MeDriver<C> {
    fn violation(&mut self, text: String) {
        if self.violations.len() < 50 {
            self.violations.push(text);
        }
    }

    /// Checks one call's answer and log against the prediction (`None`: either answer is fine)
    /// and updates the shadow: `on_ok` where fmi2OK, the error state where fmi2Error.
    fn judge(
        &mut self,
        s: &mut Subject,
        function: &str,
        status: fmi2Status,
        predicted: Option<bool>,
        on_ok: impl FnOnce(&mut Shadow),
    ) {
        self.calls += 1;
        let records = s.inst.log.records();
        s.inst.log.clear();
        let before = s.shadow;
        let ok = match status {
            fmi2OK => true,
            fmi2Error => false,
            other => {
                self.violation(format!("{function} in {:?}: status {other}", before.phase));
                return;
            }
        };
        if let Some(p) = predicted {
            if p != ok {
                self.violation(format!(
                    "{function} in {before:?}: answered {status}, the shadow predicts {}",
                    if p { "fmi2OK" } else { "fmi2Error" }
                ));
            }
        }
        let errors: Vec<&LogRecord> = records.iter().filter(|r| r.status == fmi2Error).collect();
        if ok && !records.is_empty() {
            self.violation(format!(
                "{function}: fmi2OK with messages {:?}",
                records.iter().map(|r| &r.message).collect::<Vec<_>>()
            ));
        }
        if !ok && !errors.iter().any(|r| r.category == "logStatusError" && r.message.contains(function)) {
            self.violation(format!("{function}: fmi2Error without a logStatusError message naming it: {records:?}"));
        }
        if ok {
            on_ok(&mut s.shadow);
        } else {
            s.shadow.phase = Error;
        }
    }

    /// The phase and time read back from a serialized state against the shadow.
    fn check_blob(&mut self, s: &mut Subject, after: &str) {
        self.checks += 1;
        let n = s.inst.log.len();
        let mut state: fmi2FMUstate = null_mut();
        let got = unsafe { (s.inst.api().fmi2GetFMUstate)(s.inst.c, &mut state) };
        let blob = if got == fmi2OK { s.inst.serialize(state).ok() } else { None };
        s.inst.free_state(&mut state);
        s.inst.log.truncate(n);
        match blob {
            Some(b) => {
                let (phase, time) = (blob_phase(&b), blob_time(&b));
                if phase != Some(s.shadow.phase) || time.map(f64::to_bits) != Some(s.shadow.time.to_bits()) {
                    self.violation(format!(
                        "after {after}: the state says {phase:?} at {time:?}, the shadow {:?}",
                        s.shadow
                    ));
                }
            }
            // A state holding a non-finite output is refused by design (state_blob.rs).
            None if !s.shadow.sane => {}
            None => self.violation(format!("after {after}: the state of a sane instance could not be serialized")),
        }
    }

    pub fn new(choices: C) -> MeDriver<C> {
        MeDriver {
            choices,
            subjects: Vec::new(),
            calls: 0,
            checks: 0,
            violations: Vec::new(),
            phases_seen: BTreeSet::new(),
            trace: VecDeque::new(),
        }
    }

    /// One call (or an instantiation, or a free) on an instance of one of `models`, judged.
    pub fn step(&mut self, models: &[&'static Fmu]) {
        let mut subjects = std::mem::take(&mut self.subjects);
        let what = self.call(&mut subjects, models);
        if self.trace.len() == 32 {
            self.trace.pop_front();
        }
        self.trace.push_back(what);
        for s in &subjects {
            self.phases_seen.insert(format!("{:?}", s.shadow.phase));
        }
        self.subjects = subjects;
    }

    /// Frees every FMU state and instance the driver holds.
    pub fn finish(&mut self) {
        for mut s in self.subjects.drain(..) {
            for (mut st, _) in s.states.drain(..) {
                s.inst.free_state(&mut st);
            }
            s.inst.free();
        }
    }

    fn call(&mut self, subjects: &mut Vec<Subject>, models: &[&'static Fmu]) -> String {
        if subjects.is_empty() || (subjects.len() < 4 && self.choices.chance(0.01)) {
            let fmu = models[self.choices.below(models.len())];
            let inst = fmu.instantiate_me(&format!("{} fuzzed", fmu.model));
            subjects.push(Subject { inst, shadow: fresh(), states: Vec::new() });
            return format!("fmi2Instantiate({}) as #{}", fmu.model, subjects.len() - 1);
        }
        let i = self.choices.below(subjects.len());
        if self.choices.chance(0.002) {
            let mut s = subjects.swap_remove(i);
            for (mut st, _) in s.states.drain(..) {
                s.inst.free_state(&mut st);
            }
            self.calls += 1;
            s.inst.free();
            return format!("fmi2FreeInstance(#{i})");
        }
        let s = &mut subjects[i];
        let nx = s.inst.fmu.nx;
        let phase = s.shadow.phase;
        // Half the calls are ones the standard allows in the shadow's phase, so that the run
        // goes deep into every state instead of living in the error state.
        let legal: &[usize] = match phase {
            Instantiated => &[0, 1, 1, 11, 17, 19],
            InitializationMode => &[2, 2, 9, 17, 18, 19, 23],
            EventMode => &[3, 5, 13, 14, 15, 15, 17, 18, 19, 23],
            ContinuousTimeMode => &[3, 5, 7, 9, 10, 13, 16, 17, 18, 19, 23],
            Terminated => &[4, 10, 18, 19, 20, 22],
            _ => &[4, 20, 22],
        };
        let choice =
            if self.choices.chance(0.5) { legal[self.choices.below(legal.len())] } else { self.choices.below(24) };
        let name = match choice {
            0 => self.setup_experiment(s, phase),
            1 => self.enter_initialization_mode(s, phase),
            2 => self.exit_initialization_mode(s, phase),
            3 => self.terminate(s, phase),
            4 => self.reset(s),
            5 | 6 => self.set_time(s, phase),
            7 | 8 => self.set_continuous_states(s, phase, nx),
            9..=11 => self.get_vector(s, phase, nx, choice),
            12 => self.get_event_indicators(s, phase),
            13 => self.enter_event_mode(s, phase),
            14 => self.new_discrete_states(s, phase),
            15 => self.enter_continuous_time_mode(s, phase),
            16 => self.completed_integrator_step(s, phase),
            17 => self.set_real(s, phase),
            18 => self.get_real(s, phase),
            19 => self.get_fmu_state(s),
            20 if !s.states.is_empty() => self.set_fmu_state(s),
            21 if !s.states.is_empty() => self.free_fmu_state(s),
            22 if !s.states.is_empty() => self.serialize_fmu_state(s),
            23 => self.get_directional_derivative(s, phase),
            _ => self.co_simulation_call(s),
        };
        self.check_blob(s, name);
        format!("{name} on #{i} in {phase:?} -> {:?}", s.shadow.phase)
    }

    // One method per call of `step`: each makes the call with random arguments, judges the
    // answer against the shadow, and returns the function's name.

    fn setup_experiment(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2SetupExperiment";
        let start = [0.0, 1.5, -2.0][self.choices.below(3)];
        let st = s.inst.setup_experiment(None, start, None);
        self.judge(s, name, st, Some(standard_allows_me(name, phase)), |sh| {
            sh.time = start;
            sh.start = start;
        });
        name
    }

    fn enter_initialization_mode(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2EnterInitializationMode";
        // The time becomes the start time of the experiment.
        let st = s.inst.enter_initialization_mode();
        self.judge(s, name, st, Some(standard_allows_me(name, phase)), |sh| {
            sh.phase = InitializationMode;
            sh.time = sh.start;
        });
        name
    }

    fn exit_initialization_mode(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2ExitInitializationMode";
        let st = s.inst.exit_initialization_mode();
        let predicted = if s.shadow.sane { Some(standard_allows_me(name, phase)) } else { None };
        self.judge(s, name, st, predicted, |sh| sh.phase = EventMode);
        name
    }

    fn terminate(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2Terminate";
        let st = s.inst.terminate();
        self.judge(s, name, st, Some(standard_allows_me(name, phase)), |sh| sh.phase = Terminated);
        name
    }

    fn reset(&mut self, s: &mut Subject) -> &'static str {
        let name = "fmi2Reset";
        let st = s.inst.reset();
        self.judge(s, name, st, Some(true), |sh| *sh = fresh());
        name
    }

    fn set_time(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2SetTime";
        let t = match self.choices.below(8) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1.0,
            _ => (if s.shadow.time.is_finite() { s.shadow.time } else { 0.0 }) + self.choices.uniform(0.0, 0.01),
        };
        let st = s.inst.set_time(t);
        self.judge(s, name, st, Some(standard_allows_me(name, phase) && t.is_finite()), |sh| sh.time = t);
        name
    }

    fn set_continuous_states(&mut self, s: &mut Subject, phase: Phase, nx: usize) -> &'static str {
        let name = "fmi2SetContinuousStates";
        let n = if self.choices.chance(0.1) { nx + 1 } else { nx };
        let x: Vec<f64> = (0..n).map(|_| self.choices.value()).collect();
        let finite = x.iter().all(|v| v.is_finite());
        let sane = x.iter().all(|v| v.abs() <= 1e3);
        let st = s.inst.set_states(&x);
        self.judge(s, name, st, Some(standard_allows_me(name, phase) && n == nx && finite), |sh| sh.sane &= sane);
        name
    }

    fn get_vector(&mut self, s: &mut Subject, phase: Phase, nx: usize, choice: usize) -> &'static str {
        let which = choice - 9;
        let name = ["fmi2GetContinuousStates", "fmi2GetDerivatives", "fmi2GetNominalsOfContinuousStates"][which];
        let n = if self.choices.chance(0.1) { nx - 1 } else { nx };
        let mut v = vec![f64::NAN; n];
        let me = s.inst.me();
        let f = [me.fmi2GetContinuousStates, me.fmi2GetDerivatives, me.fmi2GetNominalsOfContinuousStates][which];
        let st = unsafe { f(s.inst.c, v.as_mut_ptr(), n) };
        let predicted = standard_allows_me(name, phase) && n == nx;
        // An insane state may have non-finite derivatives or outputs: refused, by design.
        let predicted = if predicted && !s.shadow.sane && which < 2 { None } else { Some(predicted) };
        self.judge(s, name, st, predicted, |_| {});
        if st == fmi2OK && s.shadow.sane && !v.iter().all(|x| x.is_finite()) {
            self.violation(format!("{name} in {phase:?}: {v:?} from a sane instance"));
        }
        name
    }

    fn get_event_indicators(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2GetEventIndicators";
        let n = self.choices.below(2);
        let mut v = [0.0];
        let st = unsafe {
            (s.inst.me().fmi2GetEventIndicators)(s.inst.c, if n == 0 { null_mut() } else { v.as_mut_ptr() }, n)
        };
        self.judge(s, name, st, Some(standard_allows_me(name, phase) && n == 0), |_| {});
        name
    }

    fn enter_event_mode(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2EnterEventMode";
        let st = s.inst.enter_event_mode();
        self.judge(s, name, st, Some(standard_allows_me(name, phase)), |sh| sh.phase = EventMode);
        name
    }

    fn new_discrete_states(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2NewDiscreteStates";
        let (st, info) = s.inst.new_discrete_states();
        let predicted = if s.shadow.sane { Some(standard_allows_me(name, phase)) } else { None };
        self.judge(s, name, st, predicted, |_| {});
        if st == fmi2OK && info != fmi2EventInfo::default() {
            self.violation(format!("fmi2NewDiscreteStates: {info:?}"));
        }
        name
    }

    fn enter_continuous_time_mode(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2EnterContinuousTimeMode";
        let st = s.inst.enter_continuous_time_mode();
        let predicted = if s.shadow.sane { Some(standard_allows_me(name, phase)) } else { None };
        self.judge(s, name, st, predicted, |sh| sh.phase = ContinuousTimeMode);
        name
    }

    fn completed_integrator_step(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2CompletedIntegratorStep";
        let (st, enter, terminate) = s.inst.completed_integrator_step();
        self.judge(s, name, st, Some(standard_allows_me(name, phase)), |_| {});
        if st == fmi2OK && (enter, terminate) != (fmi2False, fmi2False) {
            self.violation(format!("fmi2CompletedIntegratorStep: {enter} {terminate}"));
        }
        name
    }

    fn set_real(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2SetReal";
        let input = s.inst.fmu.roles().input;
        let x = self.choices.value();
        let st = s.inst.set_real(&[input.vr], &[x]);
        // The framework accepts inputs in instantiated too (a reported disagreement
        // with the table's footnote (1), see me_state_matrix.rs).
        let settable = standard_may_set_me(input, phase) || phase == Instantiated;
        self.judge(s, name, st, Some(settable && x.is_finite()), |sh| sh.sane &= x.abs() <= 1e3);
        name
    }

    fn get_real(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2GetReal";
        let outputs = s.inst.fmu.outputs();
        let got = s.inst.get_real(&outputs);
        let st = got.as_ref().map_or_else(|e| *e, |_| fmi2OK);
        let predicted = if s.shadow.sane { Some(standard_allows_me(name, phase)) } else { None };
        self.judge(s, name, st, predicted, |_| {});
        if let (Ok(y), true, false) = (&got, s.shadow.sane, phase == Error) {
            if !y.iter().all(|v| v.is_finite()) {
                self.violation(format!("outputs {y:?} of a sane instance"));
            }
        }
        name
    }

    fn get_fmu_state(&mut self, s: &mut Subject) -> &'static str {
        let name = "fmi2GetFMUstate";
        let mut st_ptr: fmi2FMUstate = null_mut();
        let st = unsafe { (s.inst.api().fmi2GetFMUstate)(s.inst.c, &mut st_ptr) };
        self.judge(s, name, st, Some(true), |_| {});
        if st == fmi2OK {
            if s.states.iter().any(|(p, _)| *p == st_ptr) || st_ptr.is_null() {
                self.violation(format!("fmi2GetFMUstate gave {st_ptr:?}, aliasing a live state"));
            }
            s.states.push((st_ptr, s.shadow));
        }
        name
    }

    fn set_fmu_state(&mut self, s: &mut Subject) -> &'static str {
        let name = "fmi2SetFMUstate";
        let (ptr, taken) = s.states[self.choices.below(s.states.len())];
        let st = s.inst.set_state(ptr);
        self.judge(s, name, st, Some(true), |sh| *sh = taken);
        name
    }

    fn free_fmu_state(&mut self, s: &mut Subject) -> &'static str {
        let name = "fmi2FreeFMUstate";
        let (mut ptr, _) = s.states.swap_remove(self.choices.below(s.states.len()));
        let st = s.inst.free_state(&mut ptr);
        self.judge(s, name, st, Some(true), |_| {});
        name
    }

    fn serialize_fmu_state(&mut self, s: &mut Subject) -> &'static str {
        // Serialize, deserialize, serialize again: the same bytes, the taken phase and time.
        let name = "fmi2SerializeFMUstate";
        let (ptr, taken) = s.states[self.choices.below(s.states.len())];
        let blob = s.inst.serialize(ptr);
        let st = blob.as_ref().map_or_else(|e| *e, |_| fmi2OK);
        self.judge(s, name, st, if taken.sane { Some(true) } else { None }, |_| {});
        if let Ok(blob) = blob {
            if blob_phase(&blob) != Some(taken.phase)
                || blob_time(&blob).map(f64::to_bits) != Some(taken.time.to_bits())
            {
                self.violation(format!(
                    "a state taken at {taken:?} serialized as {:?} at {:?}",
                    blob_phase(&blob),
                    blob_time(&blob)
                ));
            }
            let (st, mut copy) = s.inst.deserialize(&blob);
            self.judge(s, "fmi2DeSerializeFMUstate", st, Some(true), |_| {});
            if st == fmi2OK {
                match s.inst.serialize(copy) {
                    Ok(again) if again == blob => {}
                    other => self.violation(format!("the round trip of a blob gave {:?}", other.map(|b| b.len()))),
                }
                s.inst.free_state(&mut copy);
                s.inst.log.clear();
            }
        }
        name
    }

    fn get_directional_derivative(&mut self, s: &mut Subject, phase: Phase) -> &'static str {
        let name = "fmi2GetDirectionalDerivative";
        let fmu = s.inst.fmu;
        let roles = fmu.roles();
        let known = if self.choices.chance(0.2) { roles.unknown_vr } else { roles.input.vr };
        let got = s.inst.directional_derivative(&fmu.outputs(), &[known], &[1.0]);
        let st = got.as_ref().map_or_else(|e| *e, |_| fmi2OK);
        let predicted = standard_allows_me(name, phase) && known == roles.input.vr;
        self.judge(s, name, st, if s.shadow.sane || !predicted { Some(predicted) } else { None }, |_| {});
        name
    }

    fn co_simulation_call(&mut self, s: &mut Subject) -> &'static str {
        // A Co-Simulation function on a Model Exchange instance: always refused.
        let name = "fmi2DoStep";
        let st = unsafe { (s.inst.api().fmi2DoStep)(s.inst.c, s.shadow.time, 1e-3, fmi2True) };
        self.judge(s, name, st, Some(false), |_| {});
        name
    }
}
