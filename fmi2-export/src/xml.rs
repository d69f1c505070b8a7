//! `modelDescription.xml` (FMI 2.0, co-simulation) written with quick-xml + serde, and the
//! content-hash GUID. A model fills a [`ModelDescription`]; [`write`] renders it (two-space
//! indent, `<?xml ...?>` header, trailing newline) and [`content_guid`] hashes the text
//! rendered with [`GUID_PLACEHOLDER`], so any change of the interface changes the GUID and
//! nothing else does.

use serde::Serialize;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    pub model_name: &'static str,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description")]
    pub description: &'static str,
    #[serde(rename = "@version")]
    pub version: &'static str,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    pub naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    pub event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    pub units: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    pub log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    pub default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

#[derive(Serialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub variable_step: bool,
    #[serde(rename = "@canInterpolateInputs")]
    pub interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    pub asynchronous: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    pub no_memory_management: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    pub get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    pub serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    pub directional_derivative: bool,
}

impl CoSimulation {
    /// The capabilities of both FMUs of this workspace: synchronous, variable communication
    /// step, inputs held over a step, FMU state get/set/serialize, no derivatives.
    pub fn standard(model_identifier: &'static str) -> Self {
        Self {
            model_identifier,
            needs_execution_tool: false,
            variable_step: true,
            interpolate_inputs: false,
            max_output_derivative_order: 0,
            asynchronous: false,
            once_per_process: false,
            no_memory_management: true,
            get_set_state: true,
            serialize_state: true,
            directional_derivative: false,
        }
    }
}

#[derive(Serialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit")]
    pub units: Vec<Unit>,
}

#[derive(Serialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "BaseUnit")]
    pub base: BaseUnit,
}

#[derive(Serialize, Default)]
pub struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    pub kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    pub m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    pub s: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    pub k: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    pub rad: i32,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    pub factor: Option<f64>,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

/// A unit from its SI base-unit exponents (kg, m, s, K, rad) and optional factor.
pub fn unit(name: &'static str, [kg, m, s, k, rad]: [i32; 5], factor: Option<f64>) -> Unit {
    Unit {
        name,
        base: BaseUnit {
            kg,
            m,
            s,
            k,
            rad,
            factor,
        },
    }
}

#[derive(Serialize)]
pub struct LogCategories {
    #[serde(rename = "Category")]
    pub categories: Vec<Category>,
}

impl LogCategories {
    /// [`crate::LOG_CATEGORIES`].
    pub fn standard() -> Self {
        Self {
            categories: crate::LOG_CATEGORIES
                .iter()
                .map(|(name, description)| Category { name, description })
                .collect(),
        }
    }
}

#[derive(Serialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "@description")]
    pub description: &'static str,
}

#[derive(Serialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub start: f64,
    #[serde(rename = "@stopTime")]
    pub stop: f64,
    #[serde(rename = "@stepSize")]
    pub step: f64,
}

#[derive(Serialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    pub vars: Vec<ScalarVariable>,
}

#[derive(Serialize)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "@valueReference")]
    pub vr: u32,
    #[serde(rename = "@description")]
    pub description: &'static str,
    #[serde(rename = "@causality")]
    pub causality: &'static str,
    #[serde(rename = "@variability")]
    pub variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<&'static str>,
    #[serde(rename = "$value")]
    pub ty: TypeXml,
}

#[derive(Serialize)]
pub enum TypeXml {
    Real {
        #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
        unit: Option<&'static str>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<f64>,
    },
    Integer {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    },
    Boolean {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    },
    String {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<String>,
    },
}

#[derive(Serialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs")]
    pub outputs: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    pub initial_unknowns: Unknowns,
}

impl ModelStructure {
    /// Outputs and initial unknowns: the 1-based indices `outputs` (every output depends on
    /// every input and state: no dependency lists).
    pub fn outputs(outputs: &[usize]) -> Self {
        let u = || Unknowns {
            unknowns: outputs.iter().map(|&index| Unknown { index }).collect(),
        };
        Self {
            outputs: u(),
            initial_unknowns: u(),
        }
    }
}

#[derive(Serialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown")]
    pub unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: usize,
}

/// GUID attribute of the text that [`content_guid`] hashes.
pub const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// The document text.
pub fn write(md: &ModelDescription) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    md.serialize(ser).expect("model description serialises");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

fn fnv1a64(bytes: &[u8], seed: u64) -> u64 {
    let mut h = seed;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// A GUID from the model description text written with [`GUID_PLACEHOLDER`] as its GUID
/// (two FNV-1a 64 hashes with different seeds).
pub fn content_guid(text_with_placeholder: &str) -> String {
    let text = text_with_placeholder.as_bytes();
    let a = fnv1a64(text, 0xcbf2_9ce4_8422_2325);
    let b = fnv1a64(text, 0x6c62_272e_07bb_0142);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// A model description identified by its content GUID (both FMUs): `write_with_guid` writes the
/// XML with a given GUID; the GUID is [`content_guid`] of the XML written with
/// [`GUID_PLACEHOLDER`], computed once, so any change to the interface changes it and nothing
/// else does.
pub struct GuidedDescription {
    write_with_guid: fn(&str) -> String,
    guid: std::sync::OnceLock<String>,
}

impl GuidedDescription {
    pub const fn new(write_with_guid: fn(&str) -> String) -> Self {
        Self {
            write_with_guid,
            guid: std::sync::OnceLock::new(),
        }
    }

    /// The GUID.
    pub fn guid(&self) -> &str {
        self.guid
            .get_or_init(|| content_guid(&(self.write_with_guid)(GUID_PLACEHOLDER)))
    }

    /// The complete `modelDescription.xml`.
    pub fn xml(&self) -> String {
        (self.write_with_guid)(self.guid())
    }
}
