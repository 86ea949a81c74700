//! dr-ipm allocates nothing after its setup: a numeric update and a solve into an output of
//! the right size make no allocation at all, however many iterations run (its second attempt
//! with the fallback equilibration included).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use solvers::ldl::LdlBackend;
use solvers::random::{RandomQpSpec, Rng};
use solvers::{
    DrIpm, IpmEquilibration, IpmSettings, Settings, Solver, SolverOutput, ToleranceProfile,
};

struct Counting;

// Counted per thread: the test harness's own threads (reporting another test's end, say)
// allocate while a test counts.
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Allocations made so far on this thread.
fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_of_a_solve(
    backend: LdlBackend,
    iterations: u32,
    fallback: Option<IpmEquilibration>,
    rescue: Option<f64>,
    gmres_attempt: bool,
) -> (usize, u32) {
    let (qp, _) = RandomQpSpec::semidefinite(40).generate(&mut Rng::new(11));
    // The crossover, tried only after a solve that failed (here: stopped at the iteration
    // limit on purpose), builds the reduced KKT system of the face it guessed, a new pattern
    // each time: it allocates, and is left out of this count of the iterations' path.
    let mut solver = DrIpm::new(IpmSettings {
        backend,
        fallback_equilibration: fallback,
        rescue_centring: rescue,
        gmres_attempt,
        polish: false,
        ..IpmSettings::default()
    });
    let mut settings = Settings::for_profile(ToleranceProfile::High);
    settings.max_iterations = Some(iterations);
    solver.setup(&qp, &settings).unwrap();
    let mut out = SolverOutput::default();
    // The first solve sizes the output (and lets the dense kernels make their thread-local
    // scratch, once).
    solver.solve(&mut out);
    let mut next = qp.clone();
    next.set_q(&qp.q().iter().map(|v| v + 0.1).collect::<Vec<_>>())
        .unwrap();
    let before = allocations();
    solver.update(&next).unwrap();
    solver.solve(&mut out);
    let count = allocations() - before;
    (count, out.iterations)
}

#[test]
fn the_interior_point_allocates_nothing_after_setup() {
    for backend in [LdlBackend::Sparse, LdlBackend::Dense] {
        for fallback in [None, Some(IpmEquilibration::Ruiz)] {
            for rescue in [None, Some(0.3)] {
                for gmres in [false, true] {
                    for iterations in [2, 6] {
                        let (count, it) =
                            allocations_of_a_solve(backend, iterations, fallback, rescue, gmres);
                        // At the iteration limit, the GMRES attempt runs a second attempt, the
                        // fallback equilibration one more, and the rescue one attempt in each
                        // equilibration.
                        let equilibrations = 1 + u32::from(fallback.is_some());
                        let attempts =
                            equilibrations * (1 + u32::from(rescue.is_some())) + u32::from(gmres);
                        assert_eq!(
                            it,
                            attempts * iterations,
                            "{backend:?}, {fallback:?}, {rescue:?}, GMRES attempt {gmres}: the \
                             run stops at its iteration limit"
                        );
                        assert_eq!(
                            count, 0,
                            "{backend:?}, {fallback:?}, {rescue:?}, GMRES attempt {gmres}: \
                             {count} allocations in an update and a solve of {it} iterations"
                        );
                    }
                }
            }
        }
    }
}

/// The dual active-set method allocates nothing either, once its buffers have their sizes: a
/// numeric update and a hot-started solve of the next problem of a sequence.
#[test]
fn the_dual_active_set_method_allocates_nothing_after_setup() {
    use solvers::DualActiveSetSolver;
    let (qp, _) = RandomQpSpec::strictly_convex(30).generate(&mut Rng::new(3));
    let mut solver = DualActiveSetSolver::default();
    let settings = Settings::for_profile(ToleranceProfile::High);
    solver.setup(&qp, &settings).unwrap();
    let mut out = SolverOutput::default();
    solver.solve(&mut out);
    assert_eq!(out.status, Some(solvers::Status::Solved));
    let mut next = qp.clone();
    let mut q = qp.q().to_vec();
    for step in 0..3 {
        q.iter_mut().for_each(|v| *v += 0.01);
        next.set_q(&q).unwrap();
        let before = allocations();
        solver.update(&next).unwrap();
        solver.solve(&mut out);
        let count = allocations() - before;
        assert_eq!(out.status, Some(solvers::Status::Solved));
        // The first hot solve may grow the working-set buffers once.
        if step > 0 {
            assert_eq!(count, 0, "{count} allocations in an update and a hot solve");
        }
    }
}
