//! The plant FMU's tables (the paper's 1x3 row and a 2x5 grid) read back by the importer exactly as the writer wrote them
//! (one test binary per FMU crate: each links its FMU's exported C symbols).

mod common;

use common::md::round_trip;
use plant_model::{GridLayout, Layout};

#[test]
fn the_plant_tables_read_back_as_written() {
    round_trip(&plant_fmi::variables::variables(&Layout::paper_1x3()));
    let grid = Layout::grid(&GridLayout {
        rows: 2,
        columns: 5,
        spacing_x: 882.0,
        spacing_y: 630.0,
        initial_offset_x: 84.0,
        initial_offset_y: 0.0,
    })
    .unwrap();
    round_trip(&plant_fmi::variables::variables(&grid));
}
