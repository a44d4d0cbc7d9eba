//! Malformed or unsupported SSP files: each is rejected with a message that
//! says what is wrong and where.

use std::path::Path;

use cosim_master::ssp::SystemStructure;

const HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" name="t" version="1.0">"#;

fn with_system(body: &str) -> String {
    format!(
        "{HEAD}\n<ssd:System name=\"s\">\n{body}\n</ssd:System>\n</ssd:SystemStructureDescription>\n"
    )
}

fn component(inner: &str) -> String {
    format!(
        "<ssd:Elements><ssd:Component name=\"a\" source=\"a.fmu\">{inner}</ssd:Component></ssd:Elements>"
    )
}

fn error_of(text: &str) -> String {
    match SystemStructure::parse(text, Path::new("/x/SystemStructure.ssd")) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn assert_error(text: &str, expected: &str) {
    let e = error_of(text);
    assert!(e.starts_with("/x/SystemStructure.ssd: "), "{e}");
    assert!(e.contains(expected), "expected «{expected}» in «{e}»");
}

#[test]
fn a_minimal_valid_file_parses() {
    let sys = SystemStructure::parse(
        &with_system(&component("")),
        Path::new("/x/SystemStructure.ssd"),
    )
    .unwrap();
    assert_eq!(sys.components[0].source, Path::new("/x/a.fmu"));
    assert!(sys.connections.is_empty());
    assert_eq!(sys.experiment.step_size(), Ok(None));
}

#[test]
fn not_xml() {
    assert_error(
        "<ssd:SystemStructureDescription name=\"t\" version=\"1.0\"><ssd:System>",
        "is closed",
    );
}

#[test]
fn wrong_root() {
    assert_error(
        "<fmiModelDescription/>",
        "the root element is <fmiModelDescription>, expected <ssd:SystemStructureDescription>",
    );
}

#[test]
fn root_without_version() {
    let text = with_system("").replace(" version=\"1.0\"", "");
    assert_error(
        &text,
        "line 2: <ssd:SystemStructureDescription> needs a version attribute",
    );
}

#[test]
fn system_without_name() {
    let text = with_system("").replace("<ssd:System name=\"s\">", "<ssd:System>");
    assert_error(&text, "line 5: <ssd:System> needs a name attribute");
}

#[test]
fn no_system() {
    assert_error(
        &format!("{HEAD}</ssd:SystemStructureDescription>"),
        "no <ssd:System> element",
    );
}

#[test]
fn connection_to_the_system_itself() {
    let text = with_system(&format!(
        "{}<ssd:Connections><ssd:Connection startConnector=\"in\" endElement=\"a\" endConnector=\"u\"/></ssd:Connections>",
        component("")
    ));
    assert_error(
        &text,
        "line 6: connection .in -> a.u uses a connector of the system itself",
    );
    assert_error(&text, "connect the components directly");
}

#[test]
fn nested_system() {
    let text = with_system("<ssd:Elements><ssd:System name=\"inner\"/></ssd:Elements>");
    assert_error(&text, "nested systems (<ssd:System>) are not supported");
}

#[test]
fn component_that_is_not_an_fmu() {
    let text = with_system(
        "<ssd:Elements><ssd:Component name=\"a\" type=\"application/x-ssp-package\" source=\"a.ssp\"/></ssd:Elements>",
    );
    assert_error(
        &text,
        "component \"a\" has type=\"application/x-ssp-package\"; only FMUs (application/x-fmu-sharedlibrary) are supported",
    );
}

#[test]
fn component_without_source_and_duplicate_names() {
    assert_error(
        &with_system("<ssd:Elements><ssd:Component name=\"a\"/></ssd:Elements>"),
        "<ssd:Component> needs a source attribute",
    );
    let twice = with_system(
        "<ssd:Elements><ssd:Component name=\"a\" source=\"a.fmu\"/><ssd:Component name=\"a\" source=\"b.fmu\"/></ssd:Elements>",
    );
    assert_error(&twice, "a second component named \"a\"");
}

#[test]
fn component_name_with_a_dot() {
    let text =
        with_system("<ssd:Elements><ssd:Component name=\"a.b\" source=\"a.fmu\"/></ssd:Elements>");
    assert_error(&text, "component name \"a.b\" contains '.'");
}

#[test]
fn connector_without_kind() {
    let text = with_system(&component(
        "<ssd:Connectors><ssd:Connector name=\"u\"><ssc:Real/></ssd:Connector></ssd:Connectors>",
    ));
    assert_error(&text, "<ssd:Connector> needs a kind attribute");
}

#[test]
fn binding_without_values() {
    let text = with_system(&component(
        "<ssd:ParameterBindings><ssd:ParameterBinding/></ssd:ParameterBindings>",
    ));
    assert_error(
        &text,
        "a ParameterBinding needs a source attribute or inline ssd:ParameterValues",
    );
}

fn binding(parameters: &str) -> String {
    with_system(&component(&format!(
        "<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>\
         <ssv:ParameterSet version=\"1.0\" name=\"p\"><ssv:Parameters>{parameters}</ssv:Parameters></ssv:ParameterSet>\
         </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"
    )))
}

#[test]
fn parameter_values_are_typed_and_checked() {
    assert_error(
        &binding("<ssv:Parameter name=\"k\"><ssv:Real value=\"fast\"/></ssv:Parameter>"),
        "parameter \"k\": 'fast' is not a Real number",
    );
    assert_error(
        &binding("<ssv:Parameter name=\"n\"><ssv:Integer value=\"2.5\"/></ssv:Parameter>"),
        "parameter \"n\": '2.5' is not a 32-bit Integer",
    );
    assert_error(
        &binding("<ssv:Parameter name=\"b\"><ssv:Boolean value=\"yes\"/></ssv:Parameter>"),
        "'yes' is not a Boolean",
    );
    assert_error(
        &binding("<ssv:Parameter name=\"k\"/>"),
        "parameter \"k\" has no value element",
    );
    assert_error(
        &binding("<ssv:Parameter name=\"e\"><ssv:Enumeration value=\"red\"/></ssv:Parameter>"),
        "ssv:Enumeration values are not supported",
    );
    assert_error(
        &binding("<ssv:Parameter name=\"k\"><ssv:Real/></ssv:Parameter>"),
        "<ssv:Real> needs a value attribute",
    );
}

#[test]
fn parameter_binding_with_prefix_and_origin() {
    let text = binding("<ssv:Parameter name=\"k\"><ssv:Real value=\"2\"/></ssv:Parameter>")
        .replace(
            "<ssd:ParameterBinding>",
            "<ssd:ParameterBinding prefix=\"gain.\">",
        );
    let sys = SystemStructure::parse(&text, Path::new("/x/SystemStructure.ssd")).unwrap();
    let p = &sys.components[0].parameters[0];
    assert_eq!(p.name, "gain.k");
    assert_eq!(p.origin, "SystemStructure.ssd line 6");
}

#[test]
fn external_parameter_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("p.ssv"),
        "<?xml version=\"1.0\"?>\n<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"p\">\n<ssv:Parameters><ssv:Parameter name=\"mode\"><ssv:Integer value=\"2\"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>\n",
    )
    .unwrap();
    let text = with_system(&component(
        "<ssd:ParameterBindings><ssd:ParameterBinding source=\"p.ssv\"/></ssd:ParameterBindings>",
    ));
    let ssd = dir.path().join("SystemStructure.ssd");
    std::fs::write(&ssd, &text).unwrap();
    let sys = SystemStructure::load(&ssd).unwrap();
    let p = &sys.components[0].parameters[0];
    assert_eq!(
        (p.name.as_str(), &p.value),
        ("mode", &cosim_master::value::Value::Integer(2))
    );
    assert_eq!(p.origin, "p.ssv line 3");

    let missing = text.replace("p.ssv", "q.ssv");
    std::fs::write(&ssd, &missing).unwrap();
    let e = SystemStructure::load(&ssd).unwrap_err().to_string();
    assert!(
        e.contains("cannot read parameter file") && e.contains("q.ssv"),
        "{e}"
    );
}

#[test]
fn parameter_bindings_on_the_system_are_rejected() {
    let text = with_system("<ssd:ParameterBindings/>");
    assert_error(&text, "parameter bindings on the system are not supported");
}

#[test]
fn step_annotations_must_agree() {
    let text = format!(
        "{HEAD}<ssd:System name=\"s\"><ssd:Annotations><ssc:Annotation type=\"org.openmodelica\"><oms:Annotations xmlns:oms=\"x\"><oms:SimulationInformation><oms:FixedStepMaster description=\"oms-ma\" stepSize=\"0.002\"/></oms:SimulationInformation></oms:Annotations></ssc:Annotation></ssd:Annotations></ssd:System>\
         <ssd:DefaultExperiment startTime=\"0\" stopTime=\"1\"><ssd:Annotations><ssc:Annotation type=\"com.opensimulationplatform\"><osp:Algorithm xmlns:osp=\"y\"><osp:FixedStepAlgorithm baseStepSize=\"0.001\"/></osp:Algorithm></ssc:Annotation></ssd:Annotations></ssd:DefaultExperiment></ssd:SystemStructureDescription>"
    );
    assert_error(
        &text,
        "the libcosim annotation says baseStepSize=0.001 but the OMSimulator annotation says stepSize=0.002",
    );
    let agree = text.replace("0.002", "0.001");
    let sys = SystemStructure::parse(&agree, Path::new("/x/SystemStructure.ssd")).unwrap();
    assert_eq!(sys.experiment.step_size(), Ok(Some(0.001)));
    assert_eq!(sys.experiment.stop_time, Some(1.0));
}

#[test]
fn bad_stop_time() {
    let text = format!(
        "{HEAD}<ssd:System name=\"s\"/><ssd:DefaultExperiment stopTime=\"ten\"/></ssd:SystemStructureDescription>"
    );
    assert_error(&text, "stopTime=\"ten\" is not a number");
}

#[test]
fn missing_paths() {
    let e = SystemStructure::load("/nonexistent/system.ssd")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/nonexistent/system.ssd") && e.contains("no such file"),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let e = SystemStructure::load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("the folder has no SystemStructure.ssd"), "{e}");
    let fake = dir.path().join("x.ssp");
    std::fs::write(&fake, "not a zip").unwrap();
    let e = SystemStructure::load(&fake).unwrap_err().to_string();
    assert!(e.contains("not a readable zip archive"), "{e}");
}
