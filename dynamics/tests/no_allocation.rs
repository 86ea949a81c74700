//! The algorithms never allocate: every buffer lives in `Data` (checked with a counting global
//! allocator, after a first call).

use dynamics::nalgebra::{DMatrix, DVector, Vector3};
use dynamics::sample_models::{prismatic_robot, simple_humanoid, thesis_humanoid};
use dynamics::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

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

fn allocations_of(mut f: impl FnMut()) -> usize {
    f();
    let before = allocations();
    f();
    allocations() - before
}

#[test]
fn algorithms_do_not_allocate() {
    for model in [thesis_humanoid(), simple_humanoid(), prismatic_robot()] {
        let mut d = Data::new(&model);
        let q = initial_posture(&model);
        let v = DVector::from_fn(model.nv(), |i, _| 0.1 * (i as f64).sin());
        let a = DVector::from_fn(model.nv(), |i, _| 0.2 * (i as f64).cos());
        let fext = vec![Force::zero(); model.nbodies()];
        let mut qo = DVector::zeros(model.nq());
        let mut j6 = DMatrix::zeros(6, model.nv());
        let mut j3 = DMatrix::zeros(3, model.nv());
        let p = Vector3::new(0.1, 0.0, 0.1);
        let body = model.nbodies() - 1;
        let checks: Vec<(&str, usize)> = vec![
            (
                "forward_kinematics",
                allocations_of(|| forward_kinematics(&model, &mut d, &q).unwrap()),
            ),
            (
                "forward_kinematics_velocity",
                allocations_of(|| forward_kinematics_velocity(&model, &mut d, &q, &v).unwrap()),
            ),
            (
                "rnea",
                allocations_of(|| {
                    rnea(&model, &mut d, &q, &v, &a, Some(&fext)).unwrap();
                }),
            ),
            (
                "nonlinear_effects",
                allocations_of(|| {
                    nonlinear_effects(&model, &mut d, &q, &v).unwrap();
                }),
            ),
            (
                "crba",
                allocations_of(|| {
                    crba(&model, &mut d, &q).unwrap();
                }),
            ),
            (
                "aba",
                allocations_of(|| {
                    aba(&model, &mut d, &q, &v, &a, None).unwrap();
                }),
            ),
            (
                "centroidal_momentum_matrix",
                allocations_of(|| {
                    centroidal_momentum_matrix(&model, &mut d, &q).unwrap();
                }),
            ),
            (
                "centroidal_momentum",
                allocations_of(|| {
                    centroidal_momentum(&model, &mut d, &q, &v).unwrap();
                }),
            ),
            (
                "centroidal_dynamics",
                allocations_of(|| {
                    centroidal_dynamics(&model, &mut d, &q, &v).unwrap();
                }),
            ),
            (
                "centroidal_bias_reference",
                allocations_of(|| {
                    centroidal_bias_reference(&model, &mut d, &q, &v).unwrap();
                }),
            ),
            (
                "com",
                allocations_of(|| {
                    com(&model, &mut d, &q).unwrap();
                }),
            ),
            (
                "com_velocity",
                allocations_of(|| {
                    com_velocity(&model, &mut d, &q, &v).unwrap();
                }),
            ),
            (
                "com_jacobian",
                allocations_of(|| {
                    com_jacobian(&model, &mut d, &q).unwrap();
                }),
            ),
            (
                "contact_kinematics",
                allocations_of(|| contact_kinematics(&model, &mut d, &q, &v).unwrap()),
            ),
            (
                "frame_jacobian",
                allocations_of(|| {
                    frame_jacobian(&model, &d, body, ReferenceFrame::LocalWorldAligned, &mut j6)
                        .unwrap()
                }),
            ),
            (
                "point_jacobian",
                allocations_of(|| point_jacobian(&model, &d, body, &p, &mut j3).unwrap()),
            ),
            (
                "point_bias_acceleration",
                allocations_of(|| {
                    point_bias_acceleration(&model, &d, body, &p).unwrap();
                }),
            ),
            (
                "integrate",
                allocations_of(|| integrate(&model, &q, &v, 0.01, &mut qo).unwrap()),
            ),
        ];
        for (name, n) in checks {
            assert_eq!(n, 0, "{} allocates {n} times on {}", name, model.name());
        }
    }
}
