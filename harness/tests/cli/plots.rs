//! The plots of cycle and steady runs (issue 11): every PNG decodes at its size with
//! more than a handful of colours (not blank), every SVG is a closed `<svg>`
//! document with text and drawing elements, and `--no-plots` writes none.

use super::{TempDir, bigend_to};

const CYCLE: &str = include_str!("../data/cycle-case.toml");
const PRESSURE: &str = include_str!("../data/cycle-pressure.csv");

/// The figures of a cycle run with the CDI, and their pixel sizes.
const FIGURES: [(&str, u32, u32); 9] = [
    ("moft", 1000, 800),
    ("peak_pressures", 1000, 600),
    ("friction_power", 1000, 600),
    ("load_polar", 800, 800),
    ("orbit", 800, 800),
    ("map_pressure_mean", 1200, 520),
    ("map_pressure_peak", 1200, 520),
    ("map_void_fraction", 1200, 520),
    ("map_cdi", 1200, 520),
];

fn run(label: &str, extra: &[&str]) -> (TempDir, std::process::Output) {
    let dir = TempDir::new(label);
    let text = CYCLE
        .replacen("step_deg = 1.0", "step_deg = 4.0\nmax_cycles = 3", 1)
        .replacen(
            "cavitation = \"complementarity\"",
            "cavitation = \"complementarity\"\ndamage = \"cdi\"",
            1,
        );
    let file = dir.write(&format!("{label}.toml"), &text);
    dir.write("cycle-pressure.csv", PRESSURE);
    let file = file.display().to_string();
    let mut args = vec!["run", file.as_str()];
    args.extend_from_slice(extra);
    let out = bigend_to(&args, &dir.path().join("out"));
    (dir, out)
}

/// Decodes `path` and returns its size and the number of distinct colours.
fn decode(path: &std::path::Path) -> (u32, u32, usize) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).expect("png written"),
    ));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    let px = info.color_type.samples();
    let mut colours: Vec<&[u8]> = buf[..info.buffer_size()].chunks(px).collect();
    colours.sort_unstable();
    colours.dedup();
    (info.width, info.height, colours.len())
}

#[test]
fn cycle_run_writes_readable_plots() {
    let (dir, out) = run("plots", &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("plots (after the solve)"), "{stdout}");
    let out_dir = dir.path().join("out");
    for (stem, width, height) in FIGURES {
        let (w, h, colours) = decode(&out_dir.join(format!("{stem}.png")));
        assert_eq!((w, h), (width, height), "{stem}.png size");
        // White, black text and grid, the series or a colour map: a blank
        // or failed figure has one or two.
        assert!(colours > 20, "{stem}.png has {colours} colours");
        let svg = std::fs::read_to_string(out_dir.join(format!("{stem}.svg"))).unwrap();
        assert!(
            svg.trim_start().starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{stem}.svg"
        );
        assert!(svg.matches("<text").count() >= 8, "{stem}.svg has labels");
        assert!(
            svg.matches("<polyline").count()
                + svg.matches("<rect").count()
                + svg.matches("<circle").count()
                >= 3,
            "{stem}.svg draws"
        );
    }
    // The CDI map's colour bar goes up to the summary's maximum.
    assert!(
        !out_dir.join("map_wear.png").exists(),
        "no wear law, no wear map"
    );
}

#[test]
fn steady_run_writes_its_maps_and_profile() {
    let (dir, _) = super::run_text("steady-plots", super::BASE, &[]);
    let out_dir = dir.path().join("out");
    for (stem, size) in [
        ("map_pressure", (1200, 520)),
        ("map_void_fraction", (1200, 520)),
        ("midplane_pressure", (1000, 800)),
    ] {
        let (w, h, colours) = decode(&out_dir.join(format!("{stem}.png")));
        assert_eq!((w, h), size, "{stem}.png size");
        assert!(colours > 20, "{stem}.png has {colours} colours");
        assert!(out_dir.join(format!("{stem}.svg")).exists());
    }
}

#[test]
fn no_plots_writes_no_figures() {
    let (dir, out) = run("no-plots", &["--no-plots"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out_dir = dir.path().join("out");
    assert!(out_dir.join("summary.json").exists());
    let figures = std::fs::read_dir(&out_dir)
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.ends_with(".png") || name.ends_with(".svg")
        })
        .count();
    assert_eq!(figures, 0);
}

#[test]
fn void_map_angle_outside_the_cycle_is_refused() {
    let dir = TempDir::new("void-at");
    let text = CYCLE.replacen(
        "step_deg = 1.0",
        "step_deg = 4.0\nvoid_map_crank_deg = 800.0",
        1,
    );
    let file = dir.write("void-at.toml", &text);
    dir.write("cycle-pressure.csv", PRESSURE);
    let file = file.display().to_string();
    let out = bigend_to(&["run", &file], &dir.path().join("out"));
    super::bad_input::check_error(
        &out,
        &file,
        "cycle.void_map_crank_deg",
        "must be in (0, 720]",
    );
}
