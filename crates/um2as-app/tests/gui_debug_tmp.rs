//! tmp
use egui_kittest::Harness;
use um2as_app::gui::{App, Command, Session, Settings, Source};
#[test]
fn dump() {
    let mut s = Settings::default();
    s.view.axes = true;
    let (model, trial) = um2as_genmark::demo::test8_trial();
    let mut h = Harness::builder().with_size([1024.0, 640.0]).with_step_dt(1.0/64.0).with_max_steps(20).build_ui_state(|ui, app: &mut App| app.frame_ui(ui), App::with_session(s, Session::new(Source::Memory("test8".into()), trial, Some(model))));
    h.state_mut().push(Command::Pause);
    h.state_mut().push(Command::Seek(60));
    h.run();
    h.render().unwrap().save("/tmp/a.png").unwrap();
}
