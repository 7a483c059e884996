# Figure 17 of the fragsim study report: variants_epsR
# Written by fragsim's report generator. Re-plot with: gnuplot variants_epsR.gp
# (run in this folder; writes variants_epsR.svg and variants_epsR.png)
# Data: data/variants_epsR.csv (columns: 1=variant 2=eta 3=mean 4=se)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (0)) <= 1e-9 * abs(0) + 1e-300)
set table $d2
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (1)) <= 1e-9 * abs(1) + 1e-300)
set table $d3
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (2)) <= 1e-9 * abs(2) + 1e-300)
set table $d4
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (3)) <= 1e-9 * abs(3) + 1e-300)
set table $d5
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (4)) <= 1e-9 * abs(4) + 1e-300)
set table $d6
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (5)) <= 1e-9 * abs(5) + 1e-300)
set table $d7
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (6)) <= 1e-9 * abs(6) + 1e-300)
set table $d8
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (7)) <= 1e-9 * abs(7) + 1e-300)
set table $d9
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (8)) <= 1e-9 * abs(8) + 1e-300)
set table $d10
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (9)) <= 1e-9 * abs(9) + 1e-300)
set table $d11
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (10)) <= 1e-9 * abs(10) + 1e-300)
set table $d12
plot "data/variants_epsR.csv" using 2:3:4:1 with table if (abs($1 - (11)) <= 1e-9 * abs(11) + 1e-300)
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
set xlabel "η"
set ylabel "<ε_R>"
set key outside bottom center horizontal maxcols 3 font ",11"
set bmargin 8.8   # room for the key
set autoscale xfix
set offsets graph 0.03, graph 0.03, graph 0.1, 0
set yrange [0:*]
set title "<ε_R> against η for every variant"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "variants_epsR.svg"
plot \
  $d1 using 1:2:3 with yerrorlines lw 3 dt 1 pt 7 ps 0.7 lc rgb "#000000" title "base" noenhanced, \
  $d2 using 1:2:3 with yerrorlines lw 1.5 pt 5 ps 0.7 lc rgb "#411a65" title "lattice.xi = 0.5" noenhanced, \
  $d3 using 1:2:3 with yerrorlines lw 1.5 pt 9 ps 0.7 lc rgb "#3e3376" title "material.Y_p = 3e+09" noenhanced, \
  $d4 using 1:2:3 with yerrorlines lw 1.5 pt 11 ps 0.7 lc rgb "#3c4c87" title "material.Y_p = 1.2e+10" noenhanced, \
  $d5 using 1:2:3 with yerrorlines lw 1.5 pt 13 ps 0.7 lc rgb "#35618b" title "material.break_in_compression = true" noenhanced, \
  $d6 using 1:2:3 with yerrorlines lw 1.5 pt 7 ps 0.7 lc rgb "#2d748c" title "material.contact = \"kh\"" noenhanced, \
  $d7 using 1:2:3 with yerrorlines lw 1.5 pt 5 ps 0.7 lc rgb "#25888c" title "material.euler_bernoulli = true" noenhanced, \
  $d8 using 1:2:3 with yerrorlines lw 1.5 pt 9 ps 0.7 lc rgb "#2b9a85" title "material.mu = 0.3" noenhanced, \
  $d9 using 1:2:3 with yerrorlines lw 1.5 pt 11 ps 0.7 lc rgb "#3eab78" title "material.t_theta_deg = 1.0" noenhanced, \
  $d10 using 1:2:3 with yerrorlines lw 1.5 pt 13 ps 0.7 lc rgb "#51bd6b" title "material.t_theta_deg = 16.0" noenhanced, \
  $d11 using 1:2:3 with yerrorlines lw 1.5 pt 7 ps 0.7 lc rgb "#65cb5e" title "run.c_dt = 0.15" noenhanced, \
  $d12 using 1:2:3 with yerrorlines lw 1.5 pt 5 ps 0.7 lc rgb "#7cd14f" title "run.relax = \"none\"" noenhanced
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "variants_epsR.png"
replot
set output
