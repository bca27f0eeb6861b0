(function () {
  "use strict";
  var NS = "http://www.w3.org/2000/svg";
  var info = null, els = [], box = null, linkHistory = [], eventsShown = 0;
  var $ = function (id) { return document.getElementById(id); };

  function setInfo(i) {
    if (!i) { return; }
    info = i;
    $("session").textContent = "session " + i.session;
    $("case").textContent = "case " + i.case + " · dt = " + i.dt + " s · " + i.steps + " steps · pace " + i.pace;
    var svg = $("scene");
    while (svg.firstChild) { svg.removeChild(svg.firstChild); }
    var legend = $("legend");
    while (legend.firstChild) { legend.removeChild(legend.firstChild); }
    els = i.shapes.map(function (s) {
      var el;
      if (s.kind === "dot") {
        el = document.createElementNS(NS, "circle");
        el.setAttribute("r", s.radius);
        el.setAttribute("fill", s.colour);
      } else if (s.kind === "polygon") {
        el = document.createElementNS(NS, "polygon");
        el.setAttribute("fill", s.colour);
        el.setAttribute("fill-opacity", "0.8");
        el.setAttribute("stroke", "#1d2330");
        el.setAttribute("stroke-width", "1");
        el.setAttribute("vector-effect", "non-scaling-stroke");
      } else {
        el = document.createElementNS(NS, "polyline");
        el.setAttribute("fill", "none");
        el.setAttribute("stroke", s.colour);
        el.setAttribute("stroke-width", "3");
        el.setAttribute("stroke-linecap", "round");
        el.setAttribute("vector-effect", "non-scaling-stroke");
      }
      svg.appendChild(el);
      var li = document.createElement("li");
      var sw = document.createElement("span");
      sw.className = "swatch";
      sw.style.background = s.colour;
      li.appendChild(sw);
      li.appendChild(document.createTextNode(s.label));
      legend.appendChild(li);
      return { el: el, shape: s };
    });
    var idx = $("indices");
    while (idx.firstChild) { idx.removeChild(idx.firstChild); }
    if (i.thresholds) {
      i.indices.forEach(function (name) {
        var d = document.createElement("div");
        d.className = "idx";
        d.id = "idx-" + name;
        d.innerHTML = '<div class="label"></div><div class="bar"><div class="fill"></div><div class="limit"></div></div>';
        d.querySelector(".label").textContent = name;
        idx.appendChild(d);
      });
    } else {
      var p = document.createElement("p");
      p.className = "none";
      p.textContent = "no person in this case";
      idx.appendChild(p);
    }
    if (!i.has_link) { $("link-force").textContent = "no link in this case"; }
  }

  function fmt(v, n) { return (Math.abs(v) < 1e-12 ? 0 : v).toFixed(n); }

  function grow(points) {
    points.forEach(function (p) {
      var x = p[0], y = -p[1];
      if (!box) {
        box = { x0: x - 1.5, x1: x + 1.5, y0: y - 1.5, y1: y + 1.5 };
      }
      var m = 0.5;
      if (x - m < box.x0) { box.x0 = x - m; }
      if (x + m > box.x1) { box.x1 = x + m; }
      if (y - m < box.y0) { box.y0 = y - m; }
      if (y + m > box.y1) { box.y1 = y + m; }
    });
  }

  function setFrame(f) {
    if (!f || !info) { return; }
    document.body.setAttribute("data-t", String(f.t));
    $("time").textContent = "t = " + f.t.toFixed(2) + " s";
    $("step").textContent = "step " + f.step + " / " + info.steps;
    $("lateness").textContent = f.lateness_ms == null ? "" : "lateness " + f.lateness_ms.toFixed(2) + " ms";
    var all = [];
    f.shapes.forEach(function (pts) { all = all.concat(pts); });
    grow(all);
    $("scene").setAttribute("viewBox", [box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0].join(" "));
    els.forEach(function (o, k) {
      var pts = f.shapes[k];
      if (!pts) { return; }
      if (o.shape.kind === "dot") {
        o.el.setAttribute("cx", pts[0][0]);
        o.el.setAttribute("cy", -pts[0][1]);
      } else {
        o.el.setAttribute("points", pts.map(function (p) { return p[0] + "," + (-p[1]); }).join(" "));
      }
      if (o.shape.alert) { o.el.classList.toggle("alert", !!f.alert); }
    });
    if (f.indices && info.thresholds) {
      info.indices.forEach(function (name, i) {
        var d = $("idx-" + name);
        if (!d) { return; }
        var th = info.thresholds[name], v = f.indices[i], r = v / th;
        d.classList.toggle("over", r > 1);
        d.querySelector(".fill").style.width = (Math.min(r, 2) * 50) + "%";
        d.querySelector(".label").textContent = name + ": " + fmt(v, 3) + " (threshold " + fmt(th, 3) + ")";
      });
    }
    if (f.link_force != null) {
      $("link-force").textContent = fmt(f.link_force, 1) + " N";
      linkHistory.push(f.link_force);
      if (linkHistory.length > 300) { linkHistory.shift(); }
      var lo = Math.min.apply(null, linkHistory.concat([0])), hi = Math.max.apply(null, linkHistory.concat([1]));
      $("link-line").setAttribute("points", linkHistory.map(function (v, i) {
        return (i * 300 / 299).toFixed(1) + "," + (78 - 76 * (v - lo) / (hi - lo)).toFixed(1);
      }).join(" "));
    }
  }

  function addEvent(e) {
    var li = document.createElement("li");
    li.className = e.kind || "model";
    li.textContent = "t = " + Number(e.t).toFixed(2) + " s: " + e.text;
    var list = $("events");
    list.insertBefore(li, list.firstChild);
    eventsShown++;
    while (list.childNodes.length > 100) { list.removeChild(list.lastChild); }
  }

  function setState(s) {
    if (!s) { return; }
    var el = $("state");
    el.textContent = s.state + (s.message ? ": " + s.message : "");
    el.className = "state " + s.state;
  }

  function snapshot(s) {
    setInfo(s.info);
    setState(s.state);
    var list = $("events");
    while (list.firstChild) { list.removeChild(list.firstChild); }
    (s.events || []).forEach(addEvent);
    // The plot's history, less the current frame's (setFrame adds it).
    linkHistory = (s.link_history || []).slice(0, -1);
    setFrame(s.frame);
  }

  snapshot(JSON.parse($("snapshot").textContent));

  Array.prototype.forEach.call(document.querySelectorAll("#controls button"), function (b) {
    b.addEventListener("click", function () {
      fetch("/control/" + b.getAttribute("data-cmd"), { method: "POST" });
    });
  });

  if (window.EventSource) {
    var es = new EventSource("/events");
    es.addEventListener("snapshot", function (m) { snapshot(JSON.parse(m.data)); });
    es.addEventListener("info", function (m) { setInfo(JSON.parse(m.data)); });
    es.addEventListener("frame", function (m) { setFrame(JSON.parse(m.data)); });
    es.addEventListener("event", function (m) { addEvent(JSON.parse(m.data)); });
    es.addEventListener("state", function (m) { setState(JSON.parse(m.data)); });
  }
})();
