// The closed loop as an SSP package (System Structure and Parameterization 1.0): `ClosedLoop.ssp`
// holds `SystemStructure.ssd` (the two components, the case parameter of the dynamics and the
// 16 connections, name to name) and the two FMUs under `resources/`. Kept free of crate-local
// paths so the integration tests can `#[path]`-include it (they need `anyhow`, `zip`, `sixdof`
// and `gnc_controller`).

use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;

/// Component names in the SSD.
pub const SSP_DYNAMICS: &str = "dynamics";
pub const SSP_CONTROLLER: &str = "controller";
/// The case the dynamics run in the package.
pub const SSP_CASE: &str = "closed-loop";

/// The `SystemStructure.ssd` of the closed loop, from the FMUs' own port tables.
pub fn closed_loop_ssd() -> String {
    let meas = sixdof::fmi2::closed_loop::MEASUREMENT_NAMES;
    let torque_in = sixdof::fmi2::closed_loop::TORQUE_NAMES;
    let ctl_in = gnc_controller::INPUT_NAMES;
    let ctl_out = gnc_controller::TORQUE_NAMES;
    let connector = |name: &str, kind: &str, ty: &str| {
        format!("          <ssd:Connector name=\"{name}\" kind=\"{kind}\"><ssc:{ty}/></ssd:Connector>\n")
    };
    let mut dyn_connectors = String::new();
    for n in meas {
        dyn_connectors += &connector(n, "output", "Real");
    }
    for n in torque_in {
        dyn_connectors += &connector(n, "input", "Real");
    }
    dyn_connectors += &connector("case", "parameter", "String");
    let mut ctl_connectors = String::new();
    for n in ctl_in {
        ctl_connectors += &connector(n, "input", "Real");
    }
    for n in ctl_out {
        ctl_connectors += &connector(n, "output", "Real");
    }
    let mut connections = String::new();
    let mut connect = |from: &str, a: &str, to: &str, b: &str| {
        connections += &format!(
            "      <ssd:Connection startElement=\"{from}\" startConnector=\"{a}\" endElement=\"{to}\" endConnector=\"{b}\"/>\n"
        );
    };
    for (a, b) in meas.iter().zip(ctl_in) {
        connect(SSP_DYNAMICS, a, SSP_CONTROLLER, b);
    }
    for (a, b) in ctl_out.iter().zip(torque_in) {
        connect(SSP_CONTROLLER, a, SSP_DYNAMICS, b);
    }
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="ClosedLoop" generationTool="fmu-build (sixdof {version})">
  <ssd:System name="ClosedLoop" description="SixDof.fmu (NESC station, case closed-loop) with GncController.fmu (LVLH-hold attitude controller), connected name to name">
    <ssd:Elements>
      <ssd:Component name="{dynamics}" type="application/x-fmu-sharedlibrary" source="resources/SixDof.fmu">
        <ssd:Connectors>
{dyn_connectors}        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="case">
                <ssv:Parameters>
                  <ssv:Parameter name="case"><ssv:String value="{case}"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="{controller}" type="application/x-fmu-sharedlibrary" source="resources/GncController.fmu">
        <ssd:Connectors>
{ctl_connectors}        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
{connections}    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime="{stop:?}"/>
</ssd:SystemStructureDescription>
"#,
        version = env!("CARGO_PKG_VERSION"),
        dynamics = SSP_DYNAMICS,
        controller = SSP_CONTROLLER,
        case = SSP_CASE,
        stop = gnc_controller::DEFAULT_STOP_TIME,
    )
}

/// Writes `out` (a zip): `SystemStructure.ssd` and the two FMUs as `resources/*.fmu`.
pub fn package_ssp(dynamics_fmu: &Path, controller_fmu: &Path, out: &Path) -> Result<()> {
    let tmp = out.with_extension("ssp.tmp");
    let file =
        std::fs::File::create(&tmp).with_context(|| format!("cannot write {}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("SystemStructure.ssd", opts)?;
    zip.write_all(closed_loop_ssd().as_bytes())?;
    for (fmu, name) in [
        (dynamics_fmu, "resources/SixDof.fmu"),
        (controller_fmu, "resources/GncController.fmu"),
    ] {
        let bytes = std::fs::read(fmu).with_context(|| format!("cannot read {}", fmu.display()))?;
        // The FMUs are zips already: stored, not deflated again.
        zip.start_file(
            name,
            zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Stored),
        )?;
        zip.write_all(&bytes)?;
    }
    zip.finish()?.sync_all()?;
    std::fs::rename(&tmp, out)
        .with_context(|| format!("cannot rename {} to {}", tmp.display(), out.display()))?;
    Ok(())
}
