//! dr-ipm's iteration loop allocates nothing: a solve stopped after 6 iterations allocates
//! exactly as often as one stopped after 2 (what allocates is the setup, and the copy of the
//! result handed back).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use solvers::ldl::LdlBackend;
use solvers::random::{RandomQpSpec, Rng};
use solvers::{DrIpm, IpmSettings, Settings, Solver, ToleranceProfile};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_of_a_solve(backend: LdlBackend, iterations: u32) -> (usize, u32) {
    let (qp, _) = RandomQpSpec::semidefinite(40).generate(&mut Rng::new(11));
    let mut solver = DrIpm::new(IpmSettings {
        backend,
        ..IpmSettings::default()
    });
    let mut settings = Settings::for_profile(ToleranceProfile::High);
    settings.max_iterations = Some(iterations);
    solver.setup(&qp, &settings).unwrap();
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let out = solver.solve();
    let count = ALLOCATIONS.load(Ordering::Relaxed) - before;
    (count, out.iterations)
}

#[test]
fn the_interior_point_loop_does_not_allocate() {
    for backend in [LdlBackend::Sparse, LdlBackend::Dense] {
        // A first solve lets the dense kernels make their thread-local scratch, once.
        allocations_of_a_solve(backend, 6);
        let (one, it1) = allocations_of_a_solve(backend, 2);
        let (many, itn) = allocations_of_a_solve(backend, 6);
        assert_eq!(
            (it1, itn),
            (2, 6),
            "{backend:?}: both runs stop at their iteration limit"
        );
        assert_eq!(
            one, many,
            "{backend:?}: {one} allocations in {it1} iteration(s), {many} in {itn}"
        );
    }
}
