//! The fuzz targets on stable: every seed and every input that ever crashed a target
//! (`fuzz/seeds/<target>/`, `fuzz/regressions/<target>/`) runs through the same function again,
//! and so do deterministic pseudo-random inputs. The FMI sequences run on the packaged FMUs'
//! shared libraries (`cargo xtask package all`), loaded as any importer loads them.

use fmi2_sequence::{
    CONTROLLER_MD, Described, FARM_CONTROLLER_MD, PLANT_MD, assert_instantiates, fmi_sequence,
};
use std::io::Read;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Deterministic bytes (xorshift64*), `n` of them.
fn noise(seed: u64, n: usize) -> Vec<u8> {
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..n)
        .map(|_| {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 56) as u8
        })
        .collect()
}

#[test]
fn every_parser_seed_and_regression_replays() {
    for (name, target) in fuzz_targets::PARSER_TARGETS {
        let seeds = fuzz_targets::replay(&root().join("fuzz/seeds").join(name), target);
        assert!(seeds > 0, "no seeds for {name}");
        fuzz_targets::replay(&root().join("fuzz/regressions").join(name), target);
        for k in 0..200 {
            target(&noise(k, 1 + (k as usize * 37) % 2000));
        }
        // Each seed with a few bytes flipped.
        let dir = root().join("fuzz/seeds").join(name);
        for entry in std::fs::read_dir(&dir).unwrap() {
            let data = std::fs::read(entry.unwrap().path()).unwrap();
            for k in 0..20u64 {
                let mut d = data.clone();
                for (i, b) in noise(k, 8).chunks(2).map(|c| (c[0], c[1])) {
                    if !d.is_empty() {
                        let at = (usize::from(i) * 7919 + k as usize * 104_729) % d.len();
                        d[at] ^= b;
                    }
                }
                target(&d);
            }
        }
    }
}

/// A packaged FMU's shared library, unpacked into `dir` and loaded.
fn load(fmu: &str, dir: &Path) -> (libloading::Library, fmi2_host::Functions) {
    let path = root().join("target/fmu").join(format!("{fmu}.fmu"));
    let file = std::fs::File::open(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run `cargo xtask package all` first (scripts/test.sh does)",
            path.display()
        )
    });
    let mut zip = zip::ZipArchive::new(file).unwrap();
    let mut so = zip.by_name(&format!("binaries/linux64/{fmu}.so")).unwrap();
    let mut bytes = Vec::new();
    so.read_to_end(&mut bytes).unwrap();
    let so_path = dir.join(format!("{fmu}.so"));
    std::fs::write(&so_path, bytes).unwrap();
    // SAFETY: our own packaged FMU binary; its initialisers are those of any Rust cdylib.
    let lib = unsafe { libloading::Library::new(&so_path) }.unwrap();
    // SAFETY: an FMI 2.0 binary exporting the standard's signatures.
    let f = unsafe { fmi2_host::Functions::load(&lib) }.unwrap();
    (lib, f)
}

#[test]
fn fmi_sequences_replay_on_the_packaged_fmus() {
    let tmp = tempfile::tempdir().unwrap();
    for (fmu, md) in [
        ("plant", PLANT_MD),
        ("controller", CONTROLLER_MD),
        ("farm_controller", FARM_CONTROLLER_MD),
    ] {
        let (_lib, f) = load(fmu, tmp.path());
        let d = Described::from_xml(md);
        // SAFETY: the FMU's own functions (kept loaded by `_lib`) and description.
        unsafe { assert_instantiates(&f, &d) };
        let target = |data: &[u8]| {
            let t = std::time::Instant::now();
            // SAFETY: as above.
            unsafe { fmi_sequence(&f, &d, data) };
            if t.elapsed().as_secs_f64() > 0.5 {
                eprintln!("SLOW {fmu} {:.1} s: {:?}", t.elapsed().as_secs_f64(), data);
            }
        };
        let name = format!("fmi_{fmu}");
        let seeds = fuzz_targets::replay(&root().join("fuzz/seeds").join(&name), target);
        assert!(seeds >= 3, "{name}: {seeds} seeds");
        fuzz_targets::replay(&root().join("fuzz/regressions").join(&name), target);
        for k in 0..300 {
            target(&noise(1000 + k, 16 + (k as usize * 13) % 400));
        }
    }
}
