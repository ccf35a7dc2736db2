#!/usr/bin/env python3
"""Parses an SVG written by `graphprox render` with an XML parser and prints
what it holds as JSON, for the C++ tests to check. Exits 1 if the file is not
well-formed XML. Every SMIL animation is checked the way a browser reads it:
values and keyTimes of equal length, keyTimes rising from 0 and, for
interpolated animations, ending at 1."""
import json
import sys
import xml.etree.ElementTree as ET

SVG = "{http://www.w3.org/2000/svg}"


def check_animation(el):
    values = el.get("values")
    keys = el.get("keyTimes")
    if values is None:
        return None
    if keys is None:
        return "values without keyTimes"
    v = values.split(";")
    k = [float(x) for x in keys.split(";")]
    if len(v) != len(k):
        return "%d values but %d keyTimes" % (len(v), len(k))
    if k[0] != 0.0:
        return "keyTimes start at %s" % k[0]
    if any(b < a for a, b in zip(k, k[1:])) or k[-1] > 1.0:
        return "keyTimes not rising within 0..1"
    if el.get("calcMode", "linear") != "discrete" and k[-1] != 1.0:
        return "an interpolated animation whose keyTimes end at %s" % k[-1]
    if el.get("dur") is None or el.get("repeatCount") != "indefinite":
        return "no dur or no indefinite repeat"
    return None


def main():
    try:
        root = ET.parse(sys.argv[1]).getroot()
    except ET.ParseError as e:
        print("not well-formed: %s" % e, file=sys.stderr)
        return 1

    def of_class(tag, cls):
        return [e for e in root.iter(SVG + tag) if e.get("class") == cls]

    robots = of_class("g", "robot")
    animations = [e for e in root.iter() if e.tag in (SVG + "animate", SVG + "animateTransform")]
    problems = [p for p in (check_animation(a) for a in animations) if p]
    summary = {
        "root": root.tag,
        "robots": len(robots),
        "robot_ids": sorted(int(g.get("data-robot")) for g in robots),
        # robots with exactly one animateTransform of their own
        "moving_robots": sum(1 for g in robots if len(g.findall(SVG + "animateTransform")) == 1),
        "goals": len(of_class("rect", "goal")),
        "trails": len(of_class("polyline", "trail")),
        "blocked_rings": len(of_class("circle", "blocked")),
        "arrived_marks": len(of_class("circle", "arrived")),
        "status_lines": [t.text for t in of_class("text", "status")],
        "animations": len(animations),
        "durations": sorted({a.get("dur") for a in animations}),
        "animation_problems": problems[:5],
    }
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
