//! The per-step algorithms never touch the heap once a Workspace exists: a counting global
//! allocator sees zero allocations over 10,000 evaluations of each.
#![allow(unsafe_code, clippy::unwrap_used)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use idlab_core::{
    christoffel, coriolis_matrix, crba, dynamics, forward_dynamics, forward_kinematics,
    gravity_torque, inertia_sum, jacobians, kinetic_energy, motor_terms, potential_energy, presets,
    rnea, Orientation, Workspace,
};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator and only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const EVALUATIONS: usize = 10_000;

#[test]
fn algorithms_do_not_allocate() {
    for robot in [presets::scara(Orientation::Vertical), presets::puma560()] {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 + 0.2).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.3 - 0.1 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 0.5 * i as f64).collect();
        let u: Vec<f64> = vec![0.1; n];
        let mut sink = 0.0;
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        for k in 0..EVALUATIONS {
            let mut stack = [0.0; 8];
            stack[..n].copy_from_slice(&q);
            stack[0] += k as f64 * 1e-6;
            let qk = &stack[..n];
            forward_kinematics(&robot, &mut ws, qk);
            jacobians(&robot, &mut ws);
            inertia_sum(&robot, &mut ws);
            crba(&robot, &mut ws);
            christoffel(&robot, &mut ws);
            coriolis_matrix(&mut ws, &qd);
            gravity_torque(&robot, &mut ws);
            motor_terms(&robot, &mut ws);
            rnea(&robot, &mut ws, &qd, &qdd);
            sink += kinetic_energy(&robot, &ws, &qd) + potential_energy(&robot, &ws);
            forward_dynamics(&robot, &mut ws, qk, &qd, &u).unwrap();
            dynamics(&robot, &mut ws, qk, &qd);
            sink += ws.qdd[0] + ws.cqd[0];
        }
        let after = ALLOCATIONS.load(Ordering::Relaxed);
        assert!(sink.is_finite());
        assert_eq!(
            after - before,
            0,
            "{}: {} allocations",
            robot.name(),
            after - before
        );
    }
}
