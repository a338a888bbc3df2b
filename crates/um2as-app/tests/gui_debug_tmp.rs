//! tmp
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use um2as_app::gui::{App, Command};
#[test]
fn dump() {
    let mut h = Harness::builder().with_size([1024.0, 640.0]).with_step_dt(1.0/64.0).with_max_steps(20).build_eframe(|cc| App::new(cc, None));
    h.state_mut().push(Command::Pause);
    h.state_mut().push(Command::ShowJoints(true));
    h.run();
    println!("window {:?}", h.get_by_label("Joints and frames").rect());
    println!("all {:?}", h.get_by_label("All joints").rect());
    h.run_steps(3);
    println!("window {:?}", h.get_by_label("Joints and frames").rect());
}
