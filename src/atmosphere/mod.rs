//! Atmosphere models (MET, constant density). Work in progress.
