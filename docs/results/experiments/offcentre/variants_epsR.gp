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
set bmargin 6.4   # room for the key
set autoscale xfix
set offsets graph 0.03, graph 0.03, graph 0.1, 0
set yrange [0:*]
set title "<ε_R> against η for every variant"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "variants_epsR.svg"
plot \
  $d1 using 1:2:3 with yerrorlines lw 3 dt 1 pt 7 ps 0.7 lc rgb "#000000" title "base" noenhanced, \
  $d2 using 1:2:3 with yerrorlines lw 1.5 pt 5 ps 0.7 lc rgb "#385a8b" title "collision.b_rel = 0.25" noenhanced, \
  $d3 using 1:2:3 with yerrorlines lw 1.5 pt 9 ps 0.7 lc rgb "#31a081" title "collision.b_rel = 0.5" noenhanced, \
  $d4 using 1:2:3 with yerrorlines lw 1.5 pt 11 ps 0.7 lc rgb "#7cd14f" title "collision.b_rel = 0.75" noenhanced
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "variants_epsR.png"
replot
set output
