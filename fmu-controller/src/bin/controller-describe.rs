//! Prints the controller FMU's `modelDescription.xml`.
#![forbid(unsafe_code)]

fn main() {
    if std::env::args().len() > 1 {
        eprintln!("usage: controller-describe");
        std::process::exit(2);
    }
    let table = controller_fmi::variables::variables();
    if let Err(p) = table.check() {
        eprintln!("controller-describe: inconsistent variable table: {p:?}");
        std::process::exit(1);
    }
    print!("{}", fmi2::write_model_description(&table));
}
