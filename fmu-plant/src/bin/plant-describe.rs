//! Prints the plant FMU's `modelDescription.xml` for a farm layout and, with `--layout-out`,
//! writes the canonical `farm.toml` that the FMU will read from its resources.
//!
//! Usage: `plant-describe [--farm FILE] [--layout-out FILE]` (default layout: the paper's 1x3).
#![forbid(unsafe_code)]

use plant_model::Layout;

fn main() {
    let mut farm: Option<String> = None;
    let mut layout_out: Option<String> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--farm" => farm = args.next(),
            "--layout-out" => layout_out = args.next(),
            "-h" | "--help" => {
                println!("usage: plant-describe [--farm FILE] [--layout-out FILE]");
                return;
            }
            other => {
                eprintln!("plant-describe: unknown argument '{other}'");
                std::process::exit(2);
            }
        }
    }
    let layout = match farm {
        Some(path) => {
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
                eprintln!("plant-describe: cannot read {path}: {e}");
                std::process::exit(1)
            });
            Layout::from_toml(&text).unwrap_or_else(|e| {
                eprintln!("plant-describe: {path}: {e}");
                std::process::exit(1)
            })
        }
        None => Layout::paper_1x3(),
    };
    if let Err(e) = layout.validate(plant_model::TurbineType::nrel_5mw_oc4().rotor.diameter) {
        eprintln!("plant-describe: {e}");
        std::process::exit(1);
    }
    // The FMU re-reads the canonical file, so the XML is generated from exactly that layout.
    let canonical = layout.to_toml();
    let layout = Layout::from_toml(&canonical).expect("canonical layout parses");
    if let Some(path) = layout_out {
        std::fs::write(&path, &canonical).unwrap_or_else(|e| {
            eprintln!("plant-describe: cannot write {path}: {e}");
            std::process::exit(1)
        });
    }
    let table = plant_fmi::variables::variables(&layout);
    if let Err(p) = table.check() {
        eprintln!("plant-describe: inconsistent variable table: {p:?}");
        std::process::exit(1);
    }
    print!("{}", fmi2::write_model_description(&table));
}
