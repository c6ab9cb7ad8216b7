name: bomb
lol: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]
lolb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
lolc: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
lold: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
lole: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
lolf: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
lolg: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
lolh: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
loli: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]
lolj: &j [*i, *i, *i, *i, *i, *i, *i, *i, *i, *i]
description: *j
