name: bomb
uav:
  start: [0, 0, 2]
  v_max: &v0 {a: 1, b: 1, c: 1, d: 1, e: 1, f: 1, g: 1, h: 1}
  x1: &v1 {a: *v0, b: *v0, c: *v0, d: *v0, e: *v0, f: *v0, g: *v0, h: *v0}
  x2: &v2 {a: *v1, b: *v1, c: *v1, d: *v1, e: *v1, f: *v1, g: *v1, h: *v1}
  x3: &v3 {a: *v2, b: *v2, c: *v2, d: *v2, e: *v2, f: *v2, g: *v2, h: *v2}
  x4: &v4 {a: *v3, b: *v3, c: *v3, d: *v3, e: *v3, f: *v3, g: *v3, h: *v3}
  x5: &v5 {a: *v4, b: *v4, c: *v4, d: *v4, e: *v4, f: *v4, g: *v4, h: *v4}
  x6: &v6 {a: *v5, b: *v5, c: *v5, d: *v5, e: *v5, f: *v5, g: *v5, h: *v5}
  x7: &v7 {a: *v6, b: *v6, c: *v6, d: *v6, e: *v6, f: *v6, g: *v6, h: *v6}
