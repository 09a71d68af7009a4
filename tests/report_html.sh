#!/usr/bin/env bash
# `rockcut report DB --out DIR` writes one self-contained index.html (issue 23): it parses,
# every plot the report lists is inline, no link points outside DIR, and where Debian's
# chromium is installed a real browser renders it (its DOM holds every plot and table, a
# screenshot is not blank). Usage: report_html.sh ROCKCUT_EXE
set -euo pipefail
exe=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cat > tiny.yaml <<'YAML'
study: tiny-report
kind: cut
defaults: {dim: 2d, material: vosges-2d, fidelity: test, back_rake_deg: 15, cut_length_mm: 2, seed: 1}
cutters:
  sharp: {cutter: polyline2d, edge: sharp}
  worn: {cutter: polyline2d, edge: blunt, wearflat_mm: 0.5}
factors:
  doc_mm: [0.5, 1.0]
  cutter: [sharp, worn]
YAML
"$exe" run tiny.yaml --quiet --db tiny.db >/dev/null
"$exe" report tiny.db --out rep --format json > report.json
python3 - "$work/rep" report.json <<'PY'
import html.parser, json, os, sys
d, rep = sys.argv[1], json.load(open(sys.argv[2]))
class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(); self.svg = 0; self.tables = 0; self.links = []
    def handle_starttag(self, tag, attrs):
        if tag == 'svg': self.svg += 1
        if tag == 'table': self.tables += 1
        for k, v in attrs:
            if k in ('href', 'src', 'xlink:href') and v and not v.startswith('#'): self.links.append(v)
p = Page(); p.feed(open(os.path.join(d, 'index.html')).read()); p.close()
svgs = [f for s in rep['sections'] for f in s['plots'] if f.endswith('.svg')]
assert svgs, 'the report drew no plot'
assert p.svg == len(svgs), f'{p.svg} inline plots, {len(svgs)} listed'
assert p.tables >= len(rep['sections']), f'{p.tables} tables for {len(rep["sections"])} sections'
for l in p.links:
    assert '://' not in l and not l.startswith('/'), f'link out of the folder: {l}'
    t = os.path.realpath(os.path.join(d, l))
    assert t.startswith(os.path.realpath(d) + os.sep) and os.path.exists(t), f'broken link: {l}'
print(f'index.html: {p.svg} plots, {p.tables} tables, {len(p.links)} links inside the folder')
open(os.path.join(d, 'expect'), 'w').write(f'{p.svg} {p.tables}')
PY
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z $browser ]]; then
  echo "chromium not installed: the browser check is skipped"
  exit 0
fi
flags=(--headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$work/profile")
timeout 120 "$browser" "${flags[@]}" --dump-dom "file://$work/rep/index.html" > dom.html 2>/dev/null
timeout 120 "$browser" "${flags[@]}" --window-size=1200,2000 --screenshot="$work/shot.png" \
  "file://$work/rep/index.html" >/dev/null 2>&1
python3 - dom.html shot.png rep/expect <<'PY'
import struct, sys, zlib
dom = open(sys.argv[1]).read()
svg, tables = map(int, open(sys.argv[3]).read().split())
assert dom.count('<svg') == svg, f'the browser built {dom.count("<svg")} plots of {svg}'
assert dom.count('<table') == tables, f'the browser built {dom.count("<table")} tables of {tables}'
png = open(sys.argv[2], 'rb').read()
assert png[:8] == b'\x89PNG\r\n\x1a\n', 'no screenshot'
pos, idat, width = 8, b'', 0
while pos < len(png):
    n, kind = struct.unpack('>I4s', png[pos:pos + 8])
    if kind == b'IHDR': width = struct.unpack('>I', png[pos + 8:pos + 12])[0]
    if kind == b'IDAT': idat += png[pos + 8:pos + 8 + n]
    pos += 12 + n
raw = zlib.decompress(idat)
assert len(set(raw[1:1 + 4 * width])) > 1 or len(set(raw)) > 2, 'blank screenshot'
distinct = len(set(raw[i:i + 3] for i in range(0, min(len(raw), 4_000_000), 3)))
assert distinct > 16, f'screenshot nearly blank ({distinct} distinct pixel values)'
print(f'chromium: {svg} plots and {tables} tables in the DOM, screenshot with {distinct} distinct values')
PY
