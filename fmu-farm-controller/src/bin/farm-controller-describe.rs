//! Prints the farm controller FMU's `modelDescription.xml` (the paper's 1x3 layout).
#![forbid(unsafe_code)]

fn main() {
    if std::env::args().len() > 1 {
        eprintln!("usage: farm-controller-describe");
        std::process::exit(2);
    }
    let table = farm_controller_fmi::variables::variables(&plant_model::Layout::paper_1x3());
    if let Err(p) = table.check() {
        eprintln!("farm-controller-describe: inconsistent variable table: {p:?}");
        std::process::exit(1);
    }
    print!("{}", fmi2::write_model_description(&table));
}
