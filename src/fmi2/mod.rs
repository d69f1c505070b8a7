//! The FMI 2.0 face of the simulation; it owns no physics.
//!
//! * [`instance`]: one FMU instance, the co-simulation state machine around a
//!   [`crate::sim::simulation::Simulation`]; this module holds the C API of the cdylib
//!   (`SixDof.so` in the FMU) that calls it.
//! * [`variables`]: the FMI variable table and the generated `modelDescription.xml`.
//! * [`master`]: a Rust FMI master that loads and drives packaged FMUs.
//! * [`closed_loop`]: the master co-simulating `SixDof.fmu` with a controller FMU.
//!
//! May import [`crate::sim`] and everything below it; never [`crate::verify`].
//!
//! The exports come from the workspace's shared export layer (`fmi2-export`, also used by the
//! controller FMU `GncController.fmu`): [`fmi2_export::export_fmi2!`] emits every `fmi2*`
//! function for [`instance::Instance`], each checking its pointers, converting the C
//! arguments, calling the safe [`instance::Instance`] method (which owns no physics: it drives
//! a [`crate::sim::simulation::Simulation`]) and logging any failure through the master's logger
//! callback (naming the function, the value reference and the instance state). Every export
//! runs under `catch_unwind`, so no panic crosses the C boundary: a panic is logged and
//! returned as `fmi2Error`, with the instance in the error state.
//!
//! Each instance owns all of its state (no mutable globals), so a process may hold many
//! instances and drive them from several threads (each instance from one thread at a time, as
//! FMI requires).
//!
//! # Safety
//! All exports are `unsafe extern "C"`: the caller (an FMI master) must pass the pointers the
//! FMI 2.0 standard prescribes: a component returned by `fmi2Instantiate` and not yet freed,
//! arrays of at least the stated length. NULL pointers are detected and reported; dangling ones
//! cannot be.

pub mod closed_loop;
pub mod instance;
pub mod master;
pub mod variables;

fmi2_export::export_fmi2!(instance::Instance);

#[cfg(test)]
mod tests {
    use super::instance::{Instance, LogSink, Phase};
    use super::*;
    use crate::sim::simulation::DataDir;
    use fmi_sys::fmi2::fmi2Component;
    use std::sync::{Arc, Mutex};

    #[test]
    fn a_panic_is_caught_logged_and_returned_as_error() {
        let log = Arc::new(Mutex::new(Vec::<String>::new()));
        let log2 = Arc::clone(&log);
        let sink: LogSink = Box::new(move |_, _, m: &str| log2.lock().unwrap().push(m.to_string()));
        let inst = Box::into_raw(Box::new(Instance::new(
            "p",
            DataDir(".".into()),
            false,
            sink,
        )));
        let s = unsafe {
            fmi2_export::ffi::call::<Instance>(inst as fmi2Component, "fmi2DoStep", |_| {
                panic!("boom")
            })
        };
        assert_eq!(s, fmi2_export::ffi::ERROR);
        let m = log.lock().unwrap().clone();
        assert!(
            m.iter()
                .any(|x| x.starts_with("fmi2DoStep: internal error (panic: boom)")),
            "{m:?}"
        );
        assert_eq!(unsafe { (*inst).phase }, Phase::Error);
        unsafe { fmi2FreeInstance(inst as fmi2Component) };
    }
}
