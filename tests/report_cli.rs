//! `report.html` in a real browser: headless Chromium (Debian's `chromium`, which `.ci/run`
//! installs; the test fails without it) opens the page that `crash` writes, with networking
//! off, at two times of the crash through the page's test hook (`report.html#t=SECONDS`: that
//! time, paused, with the time, the plots' cursor, the occupant's box on screen and any script
//! error written into `#status`). Checked: the page is self-contained and ran without errors,
//! the plots' cursor moves with the time, and the screenshots differ where the occupant is and
//! show the belt in its colour. On the design and the reference model.

use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::{occupant_into, scratch};

/// The belt's colour in the page (`BELT` in src/report/page.js), RGB.
const BELT: [u8; 3] = [0xe8, 0x70, 0x0a];
/// The browser window, CSS pixels: the animation is at the top of the page.
const WINDOW: (u32, u32) = (1200, 700);

/// Headless Chromium on `url` with `args` (`--dump-dom`, `--screenshot=...`), offline: a proxy
/// to a closed port, every host unresolvable, no background traffic, its own profile.
fn chromium(profile: &Path, args: &[String], url: &str) -> Output {
    let run = Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--no-first-run",
            "--hide-scrollbars",
            "--proxy-server=127.0.0.1:9",
            "--host-resolver-rules=MAP * ~NOTFOUND",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--window-size={},{}", WINDOW.0, WINDOW.1))
        .args(args)
        .arg(url)
        .output();
    match run {
        Ok(run) => {
            assert!(
                run.status.success(),
                "chromium failed on {url}: {}",
                String::from_utf8_lossy(&run.stderr)
            );
            run
        }
        Err(e) => panic!(
            "chromium cannot be run ({e}): install Debian's `chromium` (apt-get install chromium; \
             .ci/run installs it when it is missing)"
        ),
    }
}

/// The `data-` attributes of the page's `#status` element in Chromium's DOM at `#t=time`.
struct Status {
    attributes: Vec<(String, String)>,
}

impl Status {
    fn get(&self, name: &str) -> &str {
        self.attributes
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
            .unwrap_or_else(|| panic!("#status has no {name}: {:?}", self.attributes))
    }

    fn number(&self, name: &str) -> f64 {
        let v = self.get(name);
        v.parse()
            .unwrap_or_else(|_| panic!("#status {name}='{v}' is not a number"))
    }

    /// The occupant's box on the page in each view, CSS pixels: x0, y0, x1, y1.
    fn occupant_boxes(&self) -> Vec<[i64; 4]> {
        let v = self.get("data-occupant-boxes");
        v.split(';')
            .map(|b| {
                let n: Vec<i64> = b
                    .split(',')
                    .map(|x| x.parse().unwrap_or_else(|_| panic!("boxes '{v}'")))
                    .collect();
                [n[0], n[1], n[2], n[3]]
            })
            .collect()
    }
}

fn status(profile: &Path, page: &Path, time: f64) -> Status {
    let url = format!("file://{}#t={time}", page.display());
    let dom = chromium(profile, &["--dump-dom".to_owned()], &url);
    let dom = String::from_utf8_lossy(&dom.stdout);
    let start = dom
        .find("<div id=\"status\"")
        .unwrap_or_else(|| panic!("no #status in the DOM at t = {time}"));
    let tag = &dom[start..start + dom[start..].find('>').expect("a closed tag")];
    let mut attributes = Vec::new();
    for part in tag.split("\" ") {
        if let Some((name, value)) = part.trim().split_once("=\"") {
            let name = name.rsplit(' ').next().unwrap_or(name);
            attributes.push((name.to_owned(), value.trim_end_matches('"').to_owned()));
        }
    }
    Status { attributes }
}

/// A screenshot of the page at `#t=time`, as RGB rows.
struct Shot {
    width: usize,
    rgb: Vec<u8>,
}

impl Shot {
    fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y * self.width + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

fn screenshot(profile: &Path, page: &Path, time: f64, png: &Path) -> Shot {
    let url = format!("file://{}#t={time}", page.display());
    chromium(profile, &[format!("--screenshot={}", png.display())], &url);
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(png).expect("the screenshot"),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buffer = vec![0; reader.output_buffer_size().expect("a size")];
    let frame = reader.next_frame(&mut buffer).expect("a frame");
    let channels = match frame.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("screenshot colour type {other:?}"),
    };
    assert_eq!(frame.bit_depth, png::BitDepth::Eight);
    let (width, height) = (frame.width as usize, frame.height as usize);
    let mut rgb = Vec::with_capacity(3 * width * height);
    for y in 0..height {
        let row = &buffer[y * frame.line_size..][..channels * width];
        for px in row.chunks(channels) {
            rgb.extend_from_slice(&px[..3]);
        }
    }
    Shot { width, rgb }
}

/// Pixels of the belt's colour (to within 3 per channel) in the box.
fn belt_pixels(shot: &Shot, b: [usize; 4]) -> usize {
    (b[1]..b[3])
        .flat_map(|y| (b[0]..b[2]).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let p = shot.pixel(x, y);
            (0..3).all(|c| p[c].abs_diff(BELT[c]) <= 3)
        })
        .count()
}

fn check_report(model: &str, views: usize) {
    let out = scratch(&format!("report_{model}"));
    let run = occupant_into(&["crash", "--model", model], &out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let page = out.join("report.html");
    let html = std::fs::read_to_string(&page).expect("crash writes report.html");
    let size = html.len();
    assert!(
        (100_000..5_000_000).contains(&size),
        "report.html is {size} bytes"
    );
    // Self-contained: no external script, style sheet, image or frame.
    for external in [
        "<link",
        "src=\"http",
        "src='http",
        "url(http",
        "<iframe",
        "@import",
    ] {
        assert!(!html.contains(external), "report.html has {external}");
    }
    for figure in ["fig2_pulse.svg", "fig4_crash.svg"] {
        assert!(html.contains(figure), "{figure} not inlined");
    }

    let profile = out.join("chromium-profile");
    let times = [0.0, 0.1];
    let states: Vec<Status> = times.iter().map(|&t| status(&profile, &page, t)).collect();
    for (s, &t) in states.iter().zip(&times) {
        assert_eq!(
            s.get("data-state"),
            "ready",
            "{model} at {t} s: {:?}",
            s.attributes
        );
        assert_eq!(s.get("data-errors"), "", "{model}: script errors at {t} s");
        assert_eq!(s.number("data-time"), 1e3 * t, "the hook's time");
        assert_eq!(
            s.number("data-views"),
            views as f64,
            "uncontrolled and controlled"
        );
        assert_eq!(s.get("data-plots"), "3");
    }
    let cursor = [
        states[0].number("data-cursor-x"),
        states[1].number("data-cursor-x"),
    ];
    assert!(
        cursor[1] > cursor[0] + 50.0,
        "the plots' cursor does not follow the time: x = {cursor:?} px"
    );
    assert!(
        states[1].number("data-frame") > states[0].number("data-frame"),
        "the animation did not advance"
    );

    let shots: Vec<Shot> = times
        .iter()
        .enumerate()
        .map(|(k, &t)| screenshot(&profile, &page, t, &out.join(format!("shot{k}.png"))))
        .collect();
    // Where the occupant is in each view, at either time: it moves, and the belt is drawn on
    // it (the views within the window).
    let clip = |v: i64, max: u32| v.clamp(0, max as i64 - 1) as usize;
    let boxes = [states[0].occupant_boxes(), states[1].occupant_boxes()];
    assert_eq!(boxes[0].len(), views, "{model}: a box per view");
    let mut checked = Vec::new();
    for (view, (a, b)) in boxes[0].iter().zip(&boxes[1]).enumerate() {
        let region = [
            clip(a[0].min(b[0]), WINDOW.0),
            clip(a[1].min(b[1]), WINDOW.1),
            clip(a[2].max(b[2]), WINDOW.0),
            clip(a[3].max(b[3]), WINDOW.1),
        ];
        let area = (region[2] - region[0]) * (region[3] - region[1]);
        if a[3].max(b[3]) > WINDOW.1 as i64 || a[2].max(b[2]) > WINDOW.0 as i64 {
            continue;
        }
        checked.push(view);
        assert!(
            area > 10_000,
            "{model}: occupant region {region:?} too small"
        );
        let changed = (region[1]..region[3])
            .flat_map(|y| (region[0]..region[2]).map(move |x| (x, y)))
            .filter(|&(x, y)| shots[0].pixel(x, y) != shots[1].pixel(x, y))
            .count();
        assert!(
            changed as f64 > 0.02 * area as f64,
            "{model}: the occupant did not move: {changed} of {area} pixels changed in {region:?}"
        );
        for (k, shot) in shots.iter().enumerate() {
            let belt = belt_pixels(shot, region);
            assert!(
                belt > 100,
                "{model}: the belt is not shown in {region:?} at {} s ({belt} pixels)",
                times[k]
            );
        }
    }
    // The first row: both cases of a planar model, the first case's side and front views of a
    // spatial one.
    assert!(
        checked.starts_with(&[0, 1]),
        "{model}: only views {checked:?} within the window"
    );
    // The page's title and the first line of text above the views do not move.
    let still = (0..40)
        .flat_map(|y| (0..300).map(move |x| (x, y)))
        .filter(|&(x, y)| shots[0].pixel(x, y) != shots[1].pixel(x, y))
        .count();
    assert_eq!(still, 0, "{model}: the title changed between the shots");
}

#[test]
fn the_crash_report_shows_the_occupant_moving_in_a_browser() {
    check_report("design", 2);
}

#[test]
fn the_report_draws_any_model_from_its_generated_geometry() {
    check_report("reference", 2);
}

/// A spatial model is drawn from the side and from the front, its occupant moving in each.
#[test]
fn the_report_draws_a_spatial_model_from_the_side_and_the_front() {
    check_report("design_3d", 4);
}
