//! `GncController.so`: the FMI 2.0 Co-Simulation exports of the example attitude controller
//! ([`gnc_controller::Controller`]), emitted by the shared export layer. Nothing else lives
//! here, so the model crate can be linked into programs that also link the dynamics FMU's
//! exports (the `sixdof` library) without clashing symbols.

fmi2_export::export_fmi2!(fmi2_export::component::Component<gnc_controller::Controller>);
