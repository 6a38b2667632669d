# "Billion laughs": nested aliases that expand to 9^8 nodes if anything walks them naively.
version: 1
name: alias_bomb
frames: 1
world: &h
  - &g [&f [&e [&d [&c [&b [&a [x, x, x, x, x, x, x, x, x], *a, *a, *a, *a, *a, *a, *a, *a], *b, *b, *b, *b, *b, *b, *b, *b], *c, *c, *c, *c, *c, *c, *c, *c], *d, *d, *d, *d, *d, *d, *d, *d], *e, *e, *e, *e, *e, *e, *e, *e], *f, *f, *f, *f, *f, *f, *f, *f]
  - *g
  - *g
  - *g
  - *g
  - *g
  - *g
  - *g
  - *g
