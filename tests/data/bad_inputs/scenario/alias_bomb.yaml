# Bad input: a billion-laughs alias tree (9^20 leaves if expanded) under an unknown key.
# expect: unknown key
robot: {preset: hrp4_seed}
walk: {start: [0, 0, 0], goal: [1, 0, 0], steps: 2}
timing: {duration_s: 1}
lol0: &a0 [x, x, x, x, x, x, x, x, x]
lol1: &a1 [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]
lol2: &a2 [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]
lol3: &a3 [*a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2]
lol4: &a4 [*a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3]
lol5: &a5 [*a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4]
lol6: &a6 [*a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5]
lol7: &a7 [*a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6]
lol8: &a8 [*a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7]
lol9: &a9 [*a8, *a8, *a8, *a8, *a8, *a8, *a8, *a8, *a8]
lol10: &a10 [*a9, *a9, *a9, *a9, *a9, *a9, *a9, *a9, *a9]
lol11: &a11 [*a10, *a10, *a10, *a10, *a10, *a10, *a10, *a10, *a10]
lol12: &a12 [*a11, *a11, *a11, *a11, *a11, *a11, *a11, *a11, *a11]
lol13: &a13 [*a12, *a12, *a12, *a12, *a12, *a12, *a12, *a12, *a12]
lol14: &a14 [*a13, *a13, *a13, *a13, *a13, *a13, *a13, *a13, *a13]
lol15: &a15 [*a14, *a14, *a14, *a14, *a14, *a14, *a14, *a14, *a14]
lol16: &a16 [*a15, *a15, *a15, *a15, *a15, *a15, *a15, *a15, *a15]
lol17: &a17 [*a16, *a16, *a16, *a16, *a16, *a16, *a16, *a16, *a16]
lol18: &a18 [*a17, *a17, *a17, *a17, *a17, *a17, *a17, *a17, *a17]
lol19: &a19 [*a18, *a18, *a18, *a18, *a18, *a18, *a18, *a18, *a18]
lol20: &a20 [*a19, *a19, *a19, *a19, *a19, *a19, *a19, *a19, *a19]
