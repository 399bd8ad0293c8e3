//! The MuJoCo binding layer: version, loading errors, trapped run-time errors, warnings.

use std::sync::Arc;

use pi2grasp::mujoco::{version_string, Data, Error, Model, ObjType};

const PENDULUM: &str = r#"<mujoco>
  <compiler autolimits="true" angle="radian"/>
  <worldbody>
    <body name="link" pos="0 0 1">
      <joint name="hinge" type="hinge" axis="0 1 0" range="-1 1"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.05" mass="1"/>
      <site name="tip" pos="0 0 -0.5"/>
    </body>
  </worldbody>
  <actuator><motor name="m" joint="hinge" ctrlrange="-1 1"/></actuator>
</mujoco>"#;

#[test]
fn linked_library_is_2_2_2() {
    pi2grasp::mujoco::init().expect("version check");
    assert_eq!(version_string(), "2.2.2");
}

#[test]
fn model_from_string_has_named_objects() {
    let m = Model::from_xml_str(PENDULUM, &[]).unwrap();
    assert_eq!((m.nq(), m.nv(), m.nu()), (1, 1, 1));
    let j = m.joint("hinge").unwrap();
    assert_eq!(j.range, Some([-1.0, 1.0]));
    assert!(m.id(ObjType::Site, "tip").is_ok());
    match m.id(ObjType::Site, "no_such_site") {
        Err(Error::UnknownName { kind, name, .. }) => {
            assert_eq!((kind, name.as_str()), ("site", "no_such_site"))
        }
        other => panic!("expected UnknownName, got {other:?}"),
    }
}

#[test]
fn malformed_and_missing_models_are_errors() {
    let err = Model::from_xml_str(
        "<mujoco><worldbody><body><geom type='nonsense'/></body></worldbody>",
        &[],
    )
    .unwrap_err();
    assert!(matches!(err, Error::Load { .. }), "{err}");
    let err = Model::from_xml_str("this is not XML at all \u{0}\u{1}", &[]).unwrap_err();
    assert!(
        matches!(err, Error::Load { .. } | Error::Invalid(_)),
        "{err}"
    );
    let err = Model::from_xml_file("/definitely/not/here.xml").unwrap_err();
    assert!(matches!(err, Error::Io { .. }), "{err}");
    assert!(err.to_string().contains("/definitely/not/here.xml"));
    // The OS's reason is in the message, once, also in an error chain printed with `{:#}`.
    let chain = format!("{:#}", anyhow::Error::new(err));
    assert_eq!(chain.matches("No such file").count(), 1, "{chain}");
    // The process goes on: a good model still loads afterwards.
    assert!(Model::from_xml_str(PENDULUM, &[]).is_ok());
}

#[test]
fn runtime_error_is_trapped_not_exit() {
    // A model whose mjData gets a stack far too small for mj_step: MuJoCo 2.2.2 raises
    // mju_error("Stack overflow"), which by default prints and calls exit(1).
    let mut m = Model::from_xml_str(PENDULUM, &[]).unwrap();
    m.ffi_mut().nstack = 4;
    let mut d = Data::new(Arc::new(m)).unwrap();
    let err = d.step().unwrap_err();
    assert!(matches!(err, Error::Mujoco(_)), "{err}");
    assert!(err.to_string().contains("Stack overflow"), "{err}");
    // The state was reset and the process goes on; the error repeats as a value, never an exit.
    assert!(d.step().is_err());
}

#[test]
fn bad_state_is_counted_as_a_warning() {
    let m = Arc::new(Model::from_xml_str(PENDULUM, &[]).unwrap());
    let mut d = Data::new(m).unwrap();
    d.qvel_mut()[0] = f64::NAN;
    d.step().unwrap();
    let w = d.warnings();
    assert!(w.any(), "NaN velocity must raise a MuJoCo warning");
    assert!(w.describe().contains("bad_qvel"), "{}", w.describe());
    d.reset();
    assert!(!d.warnings().any());
}

#[test]
fn length_checked_writes() {
    let m = Arc::new(Model::from_xml_str(PENDULUM, &[]).unwrap());
    let mut d = Data::new(m).unwrap();
    assert!(matches!(
        d.set_qpos(&[0.0, 1.0]),
        Err(Error::SizeMismatch { .. })
    ));
    let mut jp = vec![0.0; 2];
    let mut jr = vec![0.0; 3];
    assert!(d.jac_site(0, &mut jp, &mut jr).is_err());
}
