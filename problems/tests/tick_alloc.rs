//! A controller tick allocates nothing in steady state: the wbc-qp controller over dr-ipm on
//! ch3-1 and the wbc-hqp controller (the cascade over dr-ipm) on ch4-1, in closed loop with the
//! contact simulator, counted by a counting global allocator over every tick after a short
//! warm-up. For the other solvers the solver's own calls may still allocate: their ticks are
//! counted with the solver's share apart, and what is left — the controller's own work — must
//! be nothing.
//!
//! The counter is per thread (as in dynamics/tests/sim.rs), so that the tests run in parallel:
//! a tick runs on the caller's thread, and none of the solvers starts threads of its own.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::rc::Rc;

use dynamics::sample_models::thesis_humanoid;
use dynamics::Model;
use problems::control::*;
use problems::wbc_hqp::WbcHqpParams;
use problems::wbc_qp::WbcQpParams;
use problems::ProblemError;
use solvers::hqp::HqpCascade;
use solvers::{solver_by_name, Qp, Settings, Solver, SolverError, SolverOutput, WarmStart};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made so far on this thread.
fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

/// A solver that counts the allocations made inside its calls.
struct CountingSolver {
    inner: Box<dyn Solver>,
    count: Rc<Cell<usize>>,
}

impl CountingSolver {
    fn counted<T>(&mut self, f: impl FnOnce(&mut dyn Solver) -> T) -> T {
        let before = allocations();
        let r = f(self.inner.as_mut());
        self.count.set(self.count.get() + allocations() - before);
        r
    }
}

impl Solver for CountingSolver {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn setup(&mut self, qp: &Qp, settings: &Settings) -> Result<(), SolverError> {
        self.counted(|s| s.setup(qp, settings))
    }
    fn update(&mut self, qp: &Qp) -> Result<(), SolverError> {
        self.counted(|s| s.update(qp))
    }
    fn warm_start(&mut self, start: &WarmStart) -> bool {
        self.counted(|s| s.warm_start(start))
    }
    fn solve(&mut self, out: &mut SolverOutput) {
        self.counted(|s| s.solve(out))
    }
}

/// What one counted tick made.
#[derive(Clone, Copy, Debug)]
struct Counted {
    /// Allocations in the whole tick.
    tick: usize,
    /// Of which inside the solver's calls.
    solver: usize,
    failed: bool,
}

/// A controller whose ticks are counted.
struct CountedController {
    inner: Box<dyn Controller>,
    solver_count: Rc<Cell<usize>>,
    ticks: Vec<Counted>,
}

impl Controller for CountedController {
    fn kind(&self) -> ControllerKind {
        self.inner.kind()
    }
    fn solver(&self) -> &str {
        self.inner.solver()
    }
    fn com_gains(&self) -> (f64, f64) {
        self.inner.com_gains()
    }
    fn set_acceptance(&mut self, acceptance: Acceptance) -> bool {
        self.inner.set_acceptance(acceptance)
    }
    fn tick(&mut self, input: &TickInput) -> Result<TickResult<'_>, ProblemError> {
        let (before, solver_before) = (allocations(), self.solver_count.get());
        let r = self.inner.tick(input);
        let (tick, solver) = (
            allocations() - before,
            self.solver_count.get() - solver_before,
        );
        // (The vector has its capacity: the push allocates nothing, and it is outside the
        // counted window anyway.)
        self.ticks.push(Counted {
            tick,
            solver,
            failed: r.as_ref().map_or(true, |r| r.failed),
        });
        r
    }
}

fn settings() -> Settings {
    Settings {
        warm_start: true,
        ..Settings::default()
    }
}

/// The cascade's Tikhonov term of the chapter 4 runs with dr-ipm (reports/sim: at the default
/// 1e-8 dr-ipm stalls on the flattest levels of some ticks).
const EPSILON: f64 = 1e-6;

fn counted_controller(model: &Model, kind: ControllerKind, solver: &str) -> CountedController {
    let count = Rc::new(Cell::new(0));
    let inner: Box<dyn Controller> = match kind {
        ControllerKind::WbcQp => Box::new(WbcQpController::with_solver(
            model,
            Box::new(CountingSolver {
                inner: solver_by_name(solver).unwrap(),
                count: count.clone(),
            }),
            settings(),
            WbcQpParams::default(),
        )),
        ControllerKind::WbcHqp if solver == solvers::hqp::NULLSPACE_HQP => {
            // The hierarchical method has no QP solver inside: the whole tick is counted.
            Box::new(WbcHqpController::with_cascade(
                model,
                HqpCascade::new(solver, settings())
                    .unwrap()
                    .with_regularization(EPSILON),
                WbcHqpParams::default(),
            ))
        }
        ControllerKind::WbcHqp => {
            let (name, c) = (solver.to_string(), count.clone());
            let factory = Box::new(move || -> Box<dyn Solver> {
                Box::new(CountingSolver {
                    inner: solver_by_name(&name).unwrap(),
                    count: c.clone(),
                })
            });
            Box::new(WbcHqpController::with_cascade(
                model,
                HqpCascade::with_factory(solver, factory, settings()).with_regularization(EPSILON),
                WbcHqpParams::default(),
            ))
        }
    };
    CountedController {
        inner,
        solver_count: count,
        ticks: Vec::new(),
    }
}

/// Runs `steps` ticks of scenario `name` (its push moved to `push_at` s when given) with the
/// controller `kind` over `solver`, and returns the counts of the ticks after the first
/// `warm_up`.
fn count_ticks(
    name: &str,
    kind: ControllerKind,
    solver: &str,
    steps: usize,
    warm_up: usize,
    push_at: Option<f64>,
) -> Vec<Counted> {
    let model = thesis_humanoid();
    let mut sc = scenario(name, &model).unwrap();
    if let Some(t) = push_at {
        sc.pushes[0].start = t;
    }
    let mut controller = counted_controller(&model, kind, solver);
    controller.ticks.reserve(steps);
    let summary = run_closed_loop(
        &model,
        &sc,
        &mut controller,
        &RunOptions::new(steps, ContactModelKind::Unilateral),
        &mut |_, _| Ok(()),
    )
    .unwrap();
    assert!(!summary.fell, "{name} with {solver}: {summary:?}");
    assert_eq!(summary.steps_run, steps);
    assert_eq!(controller.ticks.len(), steps);
    controller.ticks.split_off(warm_up)
}

const WARM_UP: usize = 5;

/// Every counted tick solved, and none allocated (the total and the worst tick in the message).
fn assert_every_tick_solves_without_allocating(ticks: &[Counted]) {
    assert!(ticks.iter().all(|t| !t.failed), "every tick solves");
    let total: usize = ticks.iter().map(|t| t.tick).sum();
    let worst = ticks.iter().map(|t| t.tick).max().unwrap();
    assert_eq!(
        total,
        0,
        "{total} allocations in {} ticks (at most {worst} in one)",
        ticks.len()
    );
}

#[test]
fn the_wbc_qp_tick_over_dr_ipm_allocates_nothing() {
    // ch3-1 with its push moved to 50 ms, so that the counted ticks include the push and the
    // recovery from it.
    let ticks = count_ticks(
        "ch3-1",
        ControllerKind::WbcQp,
        "dr-ipm",
        WARM_UP + 200,
        WARM_UP,
        Some(0.05),
    );
    assert_every_tick_solves_without_allocating(&ticks);
}

#[test]
fn the_wbc_hqp_tick_over_the_dr_ipm_cascade_allocates_nothing() {
    let ticks = count_ticks(
        "ch4-1",
        ControllerKind::WbcHqp,
        "dr-ipm",
        WARM_UP + 200,
        WARM_UP,
        None,
    );
    assert_every_tick_solves_without_allocating(&ticks);
}

#[test]
fn with_every_other_solver_only_the_solver_allocates() {
    for solver in ["clarabel", "osqp", "admm", "active-set", "active-set-dual"] {
        for (name, kind) in [
            ("ch3-1", ControllerKind::WbcQp),
            ("ch4-1", ControllerKind::WbcHqp),
        ] {
            // ADMM takes seconds per wbc-qp tick in a debug build: counted in release builds
            // only (`cargo test --release`).
            if solver == "admm" && kind == ControllerKind::WbcQp && cfg!(debug_assertions) {
                continue;
            }
            // Two ticks of warm-up: the first sizes the buffers of the problem and of one of
            // the runner's two solution buffers, the second (the first warm-started) the
            // other's.
            let (warm_up, counted) = (2, 3);
            let ticks = count_ticks(name, kind, solver, warm_up + counted, warm_up, None);
            let per_tick = |f: &dyn Fn(&Counted) -> usize| {
                ticks.iter().map(f).sum::<usize>() as f64 / ticks.len() as f64
            };
            eprintln!(
                "{name} {} over {solver}: {:.1} allocations per tick ({:.1} in the solver's calls), {} of {} ticks failed",
                kind.name(),
                per_tick(&|t| t.tick),
                per_tick(&|t| t.solver),
                ticks.iter().filter(|t| t.failed).count(),
                ticks.len()
            );
            for (k, t) in ticks.iter().enumerate() {
                // A failed tick may copy the solver's message; a solved one makes nothing of
                // its own.
                if !t.failed {
                    assert_eq!(
                        t.tick,
                        t.solver,
                        "{name} over {solver}, tick {k}: {} allocations outside the solver",
                        t.tick - t.solver
                    );
                }
            }
        }
    }
}

#[test]
fn the_wbc_hqp_tick_over_hqp_ns_allocates_nothing() {
    let ticks = count_ticks(
        "ch4-1",
        ControllerKind::WbcHqp,
        solvers::hqp::NULLSPACE_HQP,
        WARM_UP + 200,
        WARM_UP,
        None,
    );
    assert_every_tick_solves_without_allocating(&ticks);
}
