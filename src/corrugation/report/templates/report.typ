// The study report on A4, typeset by Typst from `content.json`: the data of
// `corrugation.report.pdf.report_data`, which `render_pdf` writes beside this file with
// the figures. Every string in it is set as plain text (no markup is read from it);
// every table cell comes formatted.
#let data = json("content.json")

#let ink = rgb("#222222")
#let grey = rgb("#555555")
#let rule = rgb("#444444")
#let warn = rgb("#a31515")

#set document(title: data.title, date: none)
#let margin-x = 0.75in
#set page(
  paper: "a4",
  margin: (x: margin-x, top: 0.7in, bottom: 0.85in),
  footer: context {
    set text(7pt, fill: grey)
    data.footer
    h(1fr)
    [page #counter(page).display()]
  },
)
#set text(font: "DejaVu Sans", size: 9pt, fill: ink, lang: "en", hyphenate: false)
#set par(leading: 0.42em, spacing: 0.6em)
#show raw: set text(font: "DejaVu Sans Mono", size: 7pt)
#show heading: set text(fill: ink)
#show heading.where(level: 1): set text(17pt)
#show heading.where(level: 2): set text(12.5pt)
#show heading.where(level: 2): set block(above: 1.6em, below: 0.8em)
#show heading.where(level: 3): set text(10.5pt)

// Room for `height` on this page, or a new page: an empty unbreakable block of that
// height goes first (a heading before it, being sticky, goes with it), then the space
// it took is given back.
#let needspace(height) = {
  block(breakable: false, height: height, below: 0pt)
  v(-height)
}

// A table under its numbered title and note: columns as wide as their cells, numbers
// right-aligned, the type shrunk from 7.5 pt to no less than 5.5 pt until the table fits
// the text width. A table of up to `keep-rows` rows stays on one page; a longer one
// starts where at least `min-rows` rows fit and continues on the next pages under its
// header, repeated, and "Table n (continued)".
#let keep-rows = 15
#let min-rows = 3
#let report-table(t) = context {
  let width = page.width - 2 * margin-x
  let n = t.header.len()
  let start = label("table-" + t.key)
  let grid(size, rows) = table(
    columns: n,
    align: (x, y) => if t.numeric.at(x) { right } else { left },
    stroke: none,
    inset: (x: 5pt, y: 2.2pt),
    table.hline(stroke: 0.9pt + rule),
    table.header(
      table.cell(colspan: n, inset: 0pt, context {
        if here().page() > locate(start).page() {
          block(inset: (x: 5pt, y: 3pt), text(8pt)[Table #t.number (continued).])
        }
      }),
      ..t.header.map(c => text(size, weight: "bold", c)),
      table.hline(stroke: 0.5pt + rule),
    ),
    ..rows.flatten().map(c => text(size, c)),
    table.hline(stroke: 0.9pt + rule),
  )
  let size = 7.5pt
  while size > 5.5pt and measure(grid(size, t.rows)).width > width {
    size -= 0.25pt
  }
  let caption = block(sticky: true, above: 1.4em, below: 0.5em, width: width)[
    #set text(8pt)
    #[Table #t.number. #t.title.] #t.note #start
  ]
  let first = t.rows.slice(0, if t.rows.len() <= keep-rows { t.rows.len() } else { min-rows })
  needspace(measure(caption).height + measure(grid(size, first)).height + 1.4em)
  caption
  if t.rows.len() == 0 { text(7.5pt, fill: grey)[(none)] } else { grid(size, t.rows) }
}

// A figure at the width `report_data` gives it, centred, its numbered caption below.
#let report-figure(f) = block(width: 100%, breakable: false, above: 1.8em)[
  #align(center, image(f.path, width: f.width_in * 1in))
  #v(0.3em)
  #text(8pt)[Figure #f.number. #f.title. #f.caption]
]

// A finding's compact table (many groups compared at once), small, under its sentence.
#let finding-table(t) = block(above: 0.4em, inset: (left: 8pt), table(
  columns: t.header.len(),
  align: (x, y) => if t.numeric.at(x) { right } else { left },
  stroke: none,
  inset: (x: 4pt, y: 1.6pt),
  table.hline(stroke: 0.6pt + rule),
  table.header(..t.header.map(c => text(7pt, weight: "bold", c)), table.hline(stroke: 0.4pt + rule)),
  ..t.rows.flatten().map(c => text(7pt, c)),
  table.hline(stroke: 0.6pt + rule),
))

// A finding as a bullet with a hanging indent; a warning in red behind a bar instead;
// its compact table, if it has one, below it.
#let finding(f) = {
  if f.warning {
    block(stroke: (left: 2.2pt + warn), inset: (left: 8pt, y: 1pt), above: 0.7em)[
      #set text(fill: warn)
      Warning: #f.text
    ]
  } else {
    block(above: 0.7em, inset: (left: 8pt))[#place(dx: -8pt)[•]#f.text]
  }
  if f.table != none { finding-table(f.table) }
}

= #data.title
#text(8pt, fill: grey, data.meta)

== Findings
#if data.findings.len() == 0 [This study has no analysis to report.]
#for group in data.findings {
  heading(level: 3, group.title)
  for f in group.items { finding(f) }
}
#if data.rules != "" { block(above: 1.2em, text(7.5pt, fill: grey, data.rules)) }

== Runs
#report-table(data.summary)

== Failed runs
#if data.failed_runs == none [No run failed.] else { report-table(data.failed_runs) }

#if data.figures.len() > 0 [== Figures]
#for f in data.figures { report-figure(f) }

#if data.tables.len() > 0 [== Analysis tables]
#for t in data.tables { report-table(t) }

== Configuration
#raw(data.config, block: true)

#for t in data.appendix {
  heading(level: 2, t.title)
  report-table(t)
}
