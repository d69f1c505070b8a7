//! The checked-in `modelDescription/modelDescription.xml` is the one the variable table
//! generates, and the packaged FMU has the layout FMI prescribes.

mod fmu_common;

use fmi::traits::FmiImport;
use std::io::Read;

#[test]
fn checked_in_model_description_is_the_generated_one() {
    let generated = sixdof::fmi2::variables::model_description_xml();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/modelDescription.xml"
    );
    let checked_in = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        checked_in == generated,
        "{path} differs from the model description generated from src/fmi2/variables.rs; \
         regenerate it with `cargo run --release -p fmu-build -- --model-description-only`"
    );
}

#[test]
fn packaged_fmu_layout() {
    let f = std::fs::File::open(fmu_common::fmu_path()).unwrap();
    let mut zip = zip::ZipArchive::new(f).unwrap();
    let names: Vec<String> = zip.file_names().map(str::to_string).collect();
    for required in [
        "modelDescription.xml",
        "binaries/linux64/SixDof.so",
        "resources/earth_GEMT1.gfc",
        "resources/earth_GGM05C.gfc",
        "resources/earth_EGM2008_120.gfc",
        "resources/iau1980_nutation.csv",
        "resources/cases/2.toml",
        "resources/cases/9D.toml",
    ] {
        assert!(
            names.iter().any(|n| n == required),
            "{required} missing: {names:?}"
        );
    }
    // Every data file and case file is packaged.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for e in std::fs::read_dir(root.join("data")).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            names.contains(&format!("resources/{n}")),
            "resources/{n} missing"
        );
    }
    assert_eq!(
        names
            .iter()
            .filter(|n| n.starts_with("resources/cases/"))
            .count(),
        sixdof::sim::scenario::CASES.len()
    );
    let mut md = String::new();
    zip.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut md)
        .unwrap();
    assert_eq!(md, sixdof::fmi2::variables::model_description_xml());
}

#[test]
fn the_fmi_crate_reads_the_model_description() {
    let md = fmu_common::fmu().import.model_description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.guid, sixdof::fmi2::variables::guid());
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "SixDof");
    assert_eq!(
        md.model_variables.variables.len(),
        sixdof::fmi2::variables::variables().len()
    );
    let de = md.default_experiment.as_ref().unwrap();
    assert_eq!((de.start_time(), de.stop_time()), (0.0, 28_800.0));
    assert_eq!(de.step_size(), Some(60.0));
    assert_eq!(
        md.model_structure.outputs.unknowns.len(),
        sixdof::sim::outputs::n_all_columns() - 1
    );
}
