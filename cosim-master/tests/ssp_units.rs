//! SSP 1.0 units and connection transformations: how `ssd:Units`,
//! `ssc:LinearTransformation` and `suppressUnitConversion` are read, and the
//! conversion arithmetic (expected values from the unit definitions: 1 deg =
//! pi/180 rad, T[K] = T[degC] + 273.15).

use std::path::Path;

use cosim_master::ssp::SystemStructure;
use cosim_master::system::Conversion;
use cosim_master::value::Value;

const HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" name="t" version="1.0">
<ssd:System name="s"><ssd:Elements>
<ssd:Component name="a" source="a.fmu"/><ssd:Component name="b" source="b.fmu"/>
</ssd:Elements>"#;

fn parse(connections: &str, units: &str) -> Result<SystemStructure, String> {
    let text = format!(
        "{HEAD}<ssd:Connections>{connections}</ssd:Connections></ssd:System>{units}</ssd:SystemStructureDescription>"
    );
    SystemStructure::parse(&text, Path::new("/x/SystemStructure.ssd")).map_err(|e| e.to_string())
}

const PLAIN: &str =
    r#"<ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>"#;

#[test]
fn units_are_read_with_exponents_factor_and_offset() {
    let units = r#"<ssd:Units>
      <ssc:Unit name="N"><ssc:BaseUnit kg="1" m="1" s="-2"/></ssc:Unit>
      <ssc:Unit name="deg"><ssc:BaseUnit rad="1" factor="0.017453292519943295"/></ssc:Unit>
      <ssc:Unit name="degC"><ssc:BaseUnit K="1" offset="273.15"/></ssc:Unit>
      <ssc:Unit name="1"/>
    </ssd:Units>"#;
    let ssp = parse(PLAIN, units).unwrap();
    let n = ssp.unit("N").unwrap();
    assert_eq!(n.exponents, [1, 1, -2, 0, 0, 0, 0, 0]);
    assert_eq!((n.factor, n.offset), (1.0, 0.0));
    assert_eq!(n.dimension(), "kg*m*s^-2");
    let deg = ssp.unit("deg").unwrap();
    assert_eq!(deg.factor, std::f64::consts::PI / 180.0);
    assert_eq!(ssp.unit("degC").unwrap().offset, 273.15);
    assert_eq!(ssp.unit("1").unwrap().dimension(), "1");
    assert!(ssp.unit("rad").is_none());
}

#[test]
fn malformed_units_are_rejected_with_the_line() {
    let e = parse(
        PLAIN,
        r#"<ssd:Units><ssc:Unit name="x"><ssc:BaseUnit m="1.5"/></ssc:Unit></ssd:Units>"#,
    )
    .unwrap_err();
    assert!(e.contains("m=\"1.5\" is not an integer exponent"), "{e}");
    let e = parse(
        PLAIN,
        r#"<ssd:Units><ssc:Unit name="x"><ssc:BaseUnit factor="0"/></ssc:Unit></ssd:Units>"#,
    )
    .unwrap_err();
    assert!(e.contains("finite non-zero factor"), "{e}");
    let e = parse(
        PLAIN,
        r#"<ssd:Units><ssc:Unit name="x"/><ssc:Unit name="x"/></ssd:Units>"#,
    )
    .unwrap_err();
    assert!(e.contains("a second ssc:Unit named \"x\""), "{e}");
}

#[test]
fn connection_transformations() {
    let ssp = parse(
        r#"<ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u">
             <ssc:LinearTransformation factor="2.5" offset="-1"/></ssd:Connection>
           <ssd:Connection startElement="a" startConnector="z" endElement="b" endConnector="v"
             suppressUnitConversion="true"/>"#,
        "",
    )
    .unwrap();
    assert_eq!(ssp.connections[0].linear_transformation, Some((2.5, -1.0)));
    assert!(!ssp.connections[0].suppress_unit_conversion);
    assert!(ssp.connections[1].suppress_unit_conversion);
    assert_eq!(ssp.connections[1].linear_transformation, None);

    let e = parse(
        r#"<ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u">
             <ssc:BooleanMappingTransformation/></ssd:Connection>"#,
        "",
    )
    .unwrap_err();
    assert!(e.contains("only ssc:LinearTransformation is"), "{e}");
    let e = parse(
        r#"<ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"
             suppressUnitConversion="yes"/>"#,
        "",
    )
    .unwrap_err();
    assert!(
        e.contains("suppressUnitConversion=\"yes\" is not a boolean"),
        "{e}"
    );
}

#[test]
fn conversion_between_units() {
    let deg = (std::f64::consts::PI / 180.0, 0.0);
    let rad = (1.0, 0.0);
    let c = Conversion::between_units(deg, rad);
    assert_eq!(
        c.apply(Value::Real(180.0)),
        Value::Real(std::f64::consts::PI)
    );
    let back = Conversion::between_units(rad, deg);
    assert!(
        matches!(back.apply(Value::Real(std::f64::consts::FRAC_PI_2)),
        Value::Real(x) if (x - 90.0).abs() < 1e-12)
    );
    let c_to_k = Conversion::between_units((1.0, 273.15), (1.0, 0.0));
    assert_eq!(c_to_k.apply(Value::Real(25.0)), Value::Real(298.15));
    let k_to_c = Conversion::between_units((1.0, 0.0), (1.0, 273.15));
    assert_eq!(k_to_c.apply(Value::Real(0.0)), Value::Real(-273.15));
    // the identity passes values bit for bit, and never touches non-Reals
    assert!(Conversion::between_units(rad, rad).is_identity());
    assert!(matches!(Conversion::IDENTITY.apply(Value::Real(-0.0)),
        Value::Real(x) if x.to_bits() == (-0.0f64).to_bits()));
    assert_eq!(c.apply(Value::Integer(3)), Value::Integer(3));
}
