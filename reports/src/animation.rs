//! Animations of a run for `report.html` (`Animation`): shapes whose points
//! change from frame to frame (a deck line, a person, a load), drawn as an
//! inline SVG in metres and played by one small inline script of the page
//! ([`PLAYER`]) from the frames written into the page as JSON. Nothing is
//! fetched: the page's Content-Security-Policy allows exactly that script,
//! by its SHA-256 hash.
//!
//! Coordinates are metres in the plane of the view, `x` to the right and
//! `y` up; the SVG flips `y`. Numbers are written with 4 decimals (0.1 mm),
//! so the same frames give the same bytes.

use std::fmt::Write as _;

use crate::error::{Error, Result};
use crate::html::escape_html;
use crate::render::{Rgb, format_number, nice_step};

/// How a shape is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShapeKind {
    /// An open line through its points.
    Line,
    /// A closed, filled polygon.
    Polygon,
    /// A dot of this radius (m) at its single point.
    Dot {
        /// Radius, m (> 0).
        radius_m: f64,
    },
}

/// One shape of an animation.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimShape {
    /// Legend text, e.g. `"person"`.
    pub label: String,
    /// How it is drawn.
    pub kind: ShapeKind,
    /// Its colour.
    pub colour: Rgb,
    /// Its points (m) per frame: one frame (a shape that does not move) or
    /// one per frame of the animation, each with the same number of points
    /// (1 for a dot, at least 2 for a line, 3 for a polygon).
    pub frames: Vec<Vec<(f64, f64)>>,
    /// Frames in which the shape is drawn in the alert colour (e.g. during
    /// an MII); empty for never, else one flag per frame.
    pub alert: Vec<bool>,
}

/// A value shown beside the animation and updated with each frame, e.g.
/// `link force = 123 N`.
#[derive(Debug, Clone, PartialEq)]
pub struct Readout {
    /// What it is, e.g. `"link force"`.
    pub label: String,
    /// Its unit, e.g. `"N"`.
    pub unit: String,
    /// Decimals shown.
    pub decimals: u8,
    /// One finite value per frame.
    pub values: Vec<f64>,
}

/// A validated animation.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    title: String,
    t_s: Vec<f64>,
    shapes: Vec<AnimShape>,
    readouts: Vec<Readout>,
    /// `((x_min, x_max), (y_min, y_max))`, m.
    view: ((f64, f64), (f64, f64)),
}

/// The colour of a shape in alert.
pub const ALERT: Rgb = Rgb(214, 39, 40);

impl Animation {
    /// Checks the frames (times finite and strictly increasing, at least
    /// one; every shape with one frame or one per time, each frame with the
    /// same number of finite points, enough for its kind; alert flags empty
    /// or one per frame) and sets the view: the box of every point of every
    /// frame, widened by 8% of its larger side on each side.
    pub fn new(title: impl Into<String>, t_s: Vec<f64>, shapes: Vec<AnimShape>) -> Result<Self> {
        let title = title.into();
        let bad = |reason: String| Error::Invalid(format!("animation `{title}`: {reason}"));
        if t_s.is_empty() {
            return Err(bad("no frame".into()));
        }
        for (i, t) in t_s.iter().enumerate() {
            if !t.is_finite() || (i > 0 && *t <= t_s[i - 1]) {
                return Err(bad(format!(
                    "time [{i}] = {t}: times must be finite and strictly increasing"
                )));
            }
        }
        if shapes.is_empty() {
            return Err(bad("no shape".into()));
        }
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for s in &shapes {
            let nf = s.frames.len();
            if nf != 1 && nf != t_s.len() {
                return Err(bad(format!(
                    "shape `{}`: {nf} frames, expected 1 or {}",
                    s.label,
                    t_s.len()
                )));
            }
            let np = s.frames[0].len();
            let need = match s.kind {
                ShapeKind::Line => 2,
                ShapeKind::Polygon => 3,
                ShapeKind::Dot { radius_m } => {
                    if !(radius_m.is_finite() && radius_m > 0.0) {
                        return Err(bad(format!(
                            "shape `{}`: radius {radius_m} m, expected > 0",
                            s.label
                        )));
                    }
                    1
                }
            };
            let exact = matches!(s.kind, ShapeKind::Dot { .. });
            if np < need || (exact && np != 1) {
                return Err(bad(format!(
                    "shape `{}`: {np} points, expected {}{need}",
                    s.label,
                    if exact { "" } else { "at least " }
                )));
            }
            for (k, f) in s.frames.iter().enumerate() {
                if f.len() != np {
                    return Err(bad(format!(
                        "shape `{}`, frame {k}: {} points, expected {np} as in frame 0",
                        s.label,
                        f.len()
                    )));
                }
                for &(x, y) in f {
                    if !(x.is_finite() && y.is_finite()) {
                        return Err(bad(format!(
                            "shape `{}`, frame {k}: point ({x}, {y}) is not finite",
                            s.label
                        )));
                    }
                    x0 = x0.min(x);
                    x1 = x1.max(x);
                    y0 = y0.min(y);
                    y1 = y1.max(y);
                }
            }
            if !s.alert.is_empty() && s.alert.len() != t_s.len() {
                return Err(bad(format!(
                    "shape `{}`: {} alert flags, expected 0 or {}",
                    s.label,
                    s.alert.len(),
                    t_s.len()
                )));
            }
        }
        let pad = 0.08 * (x1 - x0).max(y1 - y0).max(0.1);
        Ok(Self {
            title,
            t_s,
            shapes,
            readouts: vec![],
            view: ((x0 - pad, x1 + pad), (y0 - pad, y1 + pad)),
        })
    }

    /// Adds a readout shown under the controls: one finite value per frame
    /// (refused otherwise), at most 6 decimals.
    pub fn with_readout(mut self, readout: Readout) -> Result<Self> {
        let bad = |reason: String| {
            Error::Invalid(format!(
                "animation `{}`, readout `{}`: {reason}",
                self.title, readout.label
            ))
        };
        if readout.values.len() != self.t_s.len() {
            return Err(bad(format!(
                "{} values, expected one per frame ({})",
                readout.values.len(),
                self.t_s.len()
            )));
        }
        if let Some(i) = readout.values.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!(
                "value [{i}] = {} is not finite",
                readout.values[i]
            )));
        }
        if readout.decimals > 6 {
            return Err(bad(format!("{} decimals, at most 6", readout.decimals)));
        }
        self.readouts.push(readout);
        Ok(self)
    }

    /// The readouts.
    pub fn readouts(&self) -> &[Readout] {
        &self.readouts
    }

    /// The number of frames.
    pub fn frames(&self) -> usize {
        self.t_s.len()
    }

    /// The view, m.
    pub fn view(&self) -> ((f64, f64), (f64, f64)) {
        self.view
    }

    /// The markup of the animation as figure `number` of a page: the SVG
    /// (showing frame 0), the controls (play/pause, a slider, the frame
    /// counter, the time, the speed), a legend, the frames as JSON and the
    /// caption. Played by [`PLAYER`].
    pub fn markup(&self, caption: &str, number: usize) -> String {
        let ((x0, x1), (y0, y1)) = self.view;
        let (w, h) = (x1 - x0, y1 - y0);
        let n = self.t_s.len();
        let mut m = String::with_capacity(4096 + 40 * n * self.shapes.len());
        let _ = writeln!(
            m,
            "<figure class=\"anim\" id=\"fig-{number}\" data-frame=\"0\">\n<div class=\"anim-title\">{}</div>",
            escape_html(&self.title)
        );
        let _ = writeln!(
            m,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"anim-view\" viewBox=\"{} {} {} {}\" \
             role=\"img\" aria-label=\"{}\">",
            num(x0),
            num(-y1),
            num(w),
            num(h),
            escape_html(&self.title)
        );
        // A grid at nice steps, then the scale bar.
        let step = nice_step(w.max(h), 8);
        let stroke = "vector-effect=\"non-scaling-stroke\"";
        m.push_str("<g class=\"anim-grid\" stroke=\"#e3e6eb\" stroke-width=\"1\">");
        let mut x = (x0 / step).ceil() * step;
        while x <= x1 {
            let _ = write!(
                m,
                "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" {stroke}/>",
                num(x),
                num(-y1),
                num(-y0)
            );
            x += step;
        }
        let mut y = (y0 / step).ceil() * step;
        while y <= y1 {
            let _ = write!(
                m,
                "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" {stroke}/>",
                num(x0),
                num(-y),
                num(x1)
            );
            y += step;
        }
        m.push_str("</g>\n");
        let (bx, by) = (x0 + 0.04 * w, -(y0 + 0.05 * h));
        let _ = writeln!(
            m,
            "<g class=\"anim-scale\"><line x1=\"{0}\" y1=\"{2}\" x2=\"{1}\" y2=\"{2}\" stroke=\"#1d2330\" \
             stroke-width=\"3\" {stroke}/><text x=\"{3}\" y=\"{4}\" font-size=\"{5}\" \
             font-family=\"sans-serif\" fill=\"#1d2330\">{6} m</text></g>",
            num(bx),
            num(bx + step),
            num(by),
            num(bx),
            num(by - 0.015 * h),
            num(0.035 * h),
            format_number(step, 3)
        );
        for (k, s) in self.shapes.iter().enumerate() {
            let colour = s.colour.hex();
            let f = &s.frames[0];
            match s.kind {
                ShapeKind::Dot { radius_m } => {
                    let _ = writeln!(
                        m,
                        "<circle data-shape=\"{k}\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{colour}\"/>",
                        num(f[0].0),
                        num(-f[0].1),
                        num(radius_m)
                    );
                }
                ShapeKind::Line => {
                    let _ = writeln!(
                        m,
                        "<polyline data-shape=\"{k}\" points=\"{}\" fill=\"none\" stroke=\"{colour}\" \
                         stroke-width=\"3\" stroke-linecap=\"round\" {stroke}/>",
                        points(f)
                    );
                }
                ShapeKind::Polygon => {
                    let _ = writeln!(
                        m,
                        "<polygon data-shape=\"{k}\" points=\"{}\" fill=\"{colour}\" fill-opacity=\"0.8\" \
                         stroke=\"#1d2330\" stroke-width=\"1\" {stroke}/>",
                        points(f)
                    );
                }
            }
        }
        m.push_str("</svg>\n");
        let _ = writeln!(
            m,
            "<div class=\"anim-controls\"><button type=\"button\" class=\"anim-play\">Pause</button>\
             <input type=\"range\" class=\"anim-seek\" min=\"0\" max=\"{}\" value=\"0\" aria-label=\"frame\">\
             <span class=\"anim-frame\">frame 1 / {n}</span><span class=\"anim-time\">t = {} s</span>\
             <label>speed <select class=\"anim-speed\"><option value=\"1\">1×</option>\
             <option value=\"4\">4×</option><option value=\"16\">16×</option></select></label></div>",
            n - 1,
            fixed2(self.t_s[0])
        );
        if !self.readouts.is_empty() {
            m.push_str("<div class=\"anim-readouts\">");
            for (i, r) in self.readouts.iter().enumerate() {
                let _ = write!(
                    m,
                    "<span class=\"anim-readout\" data-readout=\"{i}\" data-label=\"{}\" \
                     data-unit=\"{}\" data-decimals=\"{}\">{} = {} {}</span>",
                    escape_html(&r.label),
                    escape_html(&r.unit),
                    r.decimals,
                    escape_html(&r.label),
                    fixed(r.values[0], r.decimals),
                    escape_html(&r.unit)
                );
            }
            m.push_str("</div>\n");
        }
        m.push_str("<ul class=\"anim-legend\">");
        for s in &self.shapes {
            let _ = write!(
                m,
                "<li><span class=\"swatch\" style=\"background:{}\"></span>{}</li>",
                s.colour.hex(),
                escape_html(&s.label)
            );
        }
        if self.shapes.iter().any(|s| s.alert.iter().any(|&a| a)) {
            let _ = write!(
                m,
                "<li><span class=\"swatch\" style=\"background:{}\"></span>during an MII</li>",
                ALERT.hex()
            );
        }
        m.push_str("</ul>\n");
        m.push_str(&self.data_json());
        let _ = writeln!(
            m,
            "\n<figcaption>Figure {number}. {}</figcaption></figure>",
            escape_html(caption)
        );
        m
    }

    /// The frames as a JSON data block (numbers only, so nothing in it can
    /// close the element): `{"t": [...], "shapes": [{"kind", "n", "p",
    /// "alert"}]}` with `p` the points frame after frame, `y` flipped.
    fn data_json(&self) -> String {
        let mut j = String::with_capacity(64 + 20 * self.t_s.len());
        j.push_str("<script type=\"application/json\" class=\"anim-data\">{\"t\":[");
        join(&mut j, self.t_s.iter().map(|&t| num(t)));
        j.push_str("],\"shapes\":[");
        for (k, s) in self.shapes.iter().enumerate() {
            if k > 0 {
                j.push(',');
            }
            let kind = match s.kind {
                ShapeKind::Dot { .. } => "dot",
                ShapeKind::Line | ShapeKind::Polygon => "points",
            };
            let _ = write!(
                j,
                "{{\"kind\":\"{kind}\",\"frames\":{},\"n\":{},\"p\":[",
                s.frames.len(),
                s.frames[0].len()
            );
            join(
                &mut j,
                s.frames
                    .iter()
                    .flatten()
                    .flat_map(|&(x, y)| [num(x), num(-y)]),
            );
            j.push_str("],\"alert\":[");
            join(&mut j, s.alert.iter().map(|&a| u8::from(a).to_string()));
            j.push_str("]}");
        }
        j.push_str("],\"readouts\":[");
        for (k, r) in self.readouts.iter().enumerate() {
            if k > 0 {
                j.push(',');
            }
            j.push('[');
            join(&mut j, r.values.iter().map(|&v| num(v)));
            j.push(']');
        }
        j.push_str("]}</script>");
        j
    }
}

/// Pushes `items` separated by commas.
fn join(out: &mut String, items: impl Iterator<Item = String>) {
    for (i, s) in items.enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(&s);
    }
}

/// `x,y x,y ...` with `y` flipped.
fn points(p: &[(f64, f64)]) -> String {
    let mut s = String::with_capacity(16 * p.len());
    for (i, &(x, y)) in p.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{},{}", num(x), num(-y));
    }
    s
}

/// A number with at most 4 decimals, trailing zeros dropped, never `-0`.
pub(crate) fn num(v: f64) -> String {
    let s = format!("{v:.4}");
    let t = s.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" || t.is_empty() {
        "0".into()
    } else {
        t.to_string()
    }
}

/// A time with 2 decimals, as the player shows it.
fn fixed2(v: f64) -> String {
    format!("{v:.2}")
}

/// A value with `decimals` decimals, as the player shows it (never `-0`).
fn fixed(v: f64, decimals: u8) -> String {
    let s = format!("{v:.*}", usize::from(decimals));
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// The player of every animation of a page: reads each figure's frames,
/// moves its shapes at the run's own pace (times the chosen speed, 25
/// updates a second), loops at the end, and updates the frame counter, the
/// time, the readouts, the slider and the figure's `data-frame` attribute. Starts playing
/// when the page loads; the button pauses and resumes it; the slider picks
/// a frame. Allowed by the page's Content-Security-Policy through its hash
/// ([`player_hash`]).
pub const PLAYER: &str = r#"(function(){"use strict";
var figs=document.querySelectorAll("figure.anim");
Array.prototype.forEach.call(figs,function(fig){
var d=JSON.parse(fig.querySelector("script.anim-data").textContent);
var t=d.t,nf=t.length,k=0,playing=true,speed=1,clock=t[0];
var shapes=d.shapes.map(function(s,i){return{el:fig.querySelector('[data-shape="'+i+'"]'),s:s};});
var counter=fig.querySelector(".anim-frame"),time=fig.querySelector(".anim-time");
var reads=Array.prototype.map.call(fig.querySelectorAll(".anim-readout"),function(el){return{el:el,v:(d.readouts||[])[Number(el.getAttribute("data-readout"))],l:el.getAttribute("data-label"),u:el.getAttribute("data-unit"),n:Number(el.getAttribute("data-decimals"))};});
var btn=fig.querySelector(".anim-play"),seek=fig.querySelector(".anim-seek"),spd=fig.querySelector(".anim-speed");
function draw(){
shapes.forEach(function(o){
var s=o.s,f=s.frames>1?k:0,b=2*s.n*f,p=s.p;
if(s.kind==="dot"){o.el.setAttribute("cx",p[b]);o.el.setAttribute("cy",p[b+1]);}
else{var a=[];for(var i=0;i<s.n;i++){a.push(p[b+2*i]+","+p[b+2*i+1]);}o.el.setAttribute("points",a.join(" "));}
if(s.alert.length){o.el.classList.toggle("alert",s.alert[k]===1);}
});
reads.forEach(function(r){if(r.v){var x=r.v[k].toFixed(r.n);if(Number(x)===0){x=(0).toFixed(r.n);}r.el.textContent=r.l+" = "+x+" "+r.u;}});
counter.textContent="frame "+(k+1)+" / "+nf;
time.textContent="t = "+t[k].toFixed(2)+" s";
seek.value=String(k);
fig.setAttribute("data-frame",String(k));
}
function tick(){
if(!playing||nf<2){return;}
clock+=0.04*speed;
if(clock>t[nf-1]){k=0;clock=t[0];}
while(k<nf-1&&t[k+1]<=clock){k++;}
draw();
}
btn.addEventListener("click",function(){playing=!playing;btn.textContent=playing?"Pause":"Play";});
seek.addEventListener("input",function(){k=Number(seek.value);clock=t[k];draw();});
spd.addEventListener("change",function(){speed=Number(spd.value);});
draw();
setInterval(tick,40);
});
})();"#;

/// The CSP source of [`PLAYER`]: `'sha256-<base64 of its SHA-256>'`.
pub fn player_hash() -> String {
    let digest = crate::digest::sha256(PLAYER.as_bytes());
    format!("'sha256-{}'", crate::html::base64(&digest))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shapes(n: usize) -> Vec<AnimShape> {
        vec![
            AnimShape {
                label: "deck".into(),
                kind: ShapeKind::Line,
                colour: Rgb(60, 60, 60),
                frames: (0..n)
                    .map(|k| vec![(-1.0, 0.1 * k as f64), (1.0, -0.1 * k as f64)])
                    .collect(),
                alert: vec![],
            },
            AnimShape {
                label: "person <block>".into(),
                kind: ShapeKind::Polygon,
                colour: Rgb(31, 119, 180),
                frames: vec![vec![(-0.2, 0.0), (0.2, 0.0), (0.2, 1.8), (-0.2, 1.8)]],
                alert: (0..n).map(|k| k == 1).collect(),
            },
            AnimShape {
                label: "CoP".into(),
                kind: ShapeKind::Dot { radius_m: 0.03 },
                colour: Rgb(0, 0, 0),
                frames: (0..n).map(|k| vec![(0.01 * k as f64, 0.0)]).collect(),
                alert: vec![],
            },
        ]
    }

    #[test]
    fn markup_holds_frame_zero_the_controls_and_the_frames() {
        let a = Animation::new("deck", vec![0.0, 0.5, 1.0], shapes(3)).unwrap();
        assert_eq!(a.frames(), 3);
        // The box of every point: x in [-1, 1], y in [-0.2, 1.8]; padded
        // by 8% of 2 m.
        let ((x0, x1), (y0, y1)) = a.view();
        approx::assert_relative_eq!(x0, -1.16, epsilon = 1e-12);
        approx::assert_relative_eq!(x1, 1.16, epsilon = 1e-12);
        approx::assert_relative_eq!(y0, -0.36, epsilon = 1e-12);
        approx::assert_relative_eq!(y1, 1.96, epsilon = 1e-12);
        let m = a.markup("A <run>", 4);
        assert!(m.contains("<figure class=\"anim\" id=\"fig-4\" data-frame=\"0\">"));
        assert!(
            m.contains("points=\"-1,0 1,0\""),
            "frame 0 of the deck, y flipped"
        );
        assert!(m.contains("points=\"-0.2,0 0.2,0 0.2,-1.8 -0.2,-1.8\""));
        assert!(m.contains("<span class=\"anim-frame\">frame 1 / 3</span>"));
        assert!(m.contains("t = 0.00 s"));
        assert!(m.contains("person &lt;block&gt;"));
        assert!(m.contains("during an MII"));
        assert!(m.contains("Figure 4. A &lt;run&gt;"));
        let json = &m[m.find("{\"t\"").unwrap()..m.find("</script>").unwrap()];
        assert!(json.starts_with("{\"t\":[0,0.5,1],\"shapes\":[{\"kind\":\"points\",\"frames\":3,\"n\":2,\"p\":[-1,0,1,0,-1,-0.1,1,0.1"));
        assert!(json.contains("\"alert\":[0,1,0]"));
        assert!(json.contains("{\"kind\":\"dot\",\"frames\":3,\"n\":1,\"p\":[0,0,0.01,0,0.02,0]"));
        assert!(!json.contains('<'));
    }

    #[test]
    fn a_readout_shows_frame_zero_and_carries_every_frame() {
        let a = Animation::new("deck", vec![0.0, 0.5, 1.0], shapes(3))
            .unwrap()
            .with_readout(Readout {
                label: "link <force>".into(),
                unit: "N".into(),
                decimals: 0,
                values: vec![-0.2, 120.4, 250.6],
            })
            .unwrap();
        assert_eq!(a.readouts().len(), 1);
        let m = a.markup("c", 1);
        assert!(
            m.contains("data-readout=\"0\" data-label=\"link &lt;force&gt;\" data-unit=\"N\" data-decimals=\"0\">link &lt;force&gt; = 0 N</span>"),
            "{m}"
        );
        let json = &m[m.find("{\"t\"").unwrap()..m.find("</script>").unwrap()];
        assert!(
            json.ends_with(",\"readouts\":[[-0.2,120.4,250.6]]}"),
            "{json}"
        );
        // One value per frame, finite.
        let base = Animation::new("deck", vec![0.0, 0.5, 1.0], shapes(3)).unwrap();
        let r = |values: Vec<f64>| Readout {
            label: "f".into(),
            unit: "N".into(),
            decimals: 1,
            values,
        };
        assert!(base.clone().with_readout(r(vec![1.0, 2.0])).is_err());
        assert!(base.with_readout(r(vec![1.0, f64::NAN, 2.0])).is_err());
        assert_eq!(fixed(-0.04, 1), "0.0");
        assert_eq!(fixed(-12.36, 1), "-12.4");
    }

    #[test]
    fn bad_frames_are_refused() {
        assert!(Animation::new("a", vec![], shapes(0)).is_err());
        assert!(Animation::new("a", vec![0.0, 0.0, 1.0], shapes(3)).is_err());
        assert!(
            Animation::new("a", vec![0.0, 1.0], shapes(3)).is_err(),
            "3 frames for 2 times"
        );
        let mut s = shapes(3);
        s[0].frames[2].push((0.0, 0.0));
        let e = Animation::new("a", vec![0.0, 0.5, 1.0], s).unwrap_err();
        assert!(e.to_string().contains("frame 2: 3 points"), "{e}");
        let mut s = shapes(3);
        s[2].frames[1][0].1 = f64::NAN;
        assert!(Animation::new("a", vec![0.0, 0.5, 1.0], s).is_err());
        let mut s = shapes(3);
        s[1].alert.pop();
        assert!(Animation::new("a", vec![0.0, 0.5, 1.0], s).is_err());
        let mut s = shapes(3);
        s[2].kind = ShapeKind::Dot { radius_m: 0.0 };
        assert!(Animation::new("a", vec![0.0, 0.5, 1.0], s).is_err());
    }

    #[test]
    fn numbers_have_four_decimals_and_no_negative_zero() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.00001), "0");
        assert_eq!(num(0.123456), "0.1235");
        assert_eq!(num(-2.5), "-2.5");
    }

    #[test]
    fn the_player_hash_is_the_sha256_of_the_player() {
        // FIPS 180-2 test vector: the hash function itself.
        let abc = crate::digest::sha256(b"abc");
        assert_eq!(
            crate::html::base64(&abc),
            "ungWv48Bz+pBQUDeXa4iI7ADYaOWF3qctBD/YfIAFa0="
        );
        let h = player_hash();
        assert!(h.starts_with("'sha256-") && h.ends_with("='"), "{h}");
        // The player holds nothing that would end its element early.
        assert!(!PLAYER.contains("</"));
    }
}
