# Figure 4 of the fragsim study report: fig04_order
# Written by fragsim's report generator. Re-plot with: gnuplot fig04_order.gp
# (run in this folder; writes fig04_order.svg and fig04_order.png)
# Data: data/fig04_order.csv (columns: 1=eta 2=mean 3=se)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig04_order.csv" using 1:2:3 with table
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
set object 1 rect from 0.56829729676003982, graph 0 to 0.61983024228758377, graph 1 behind fillcolor rgb "#f4a582" fillstyle solid 0.30 noborder
set arrow 1 from 0.59406376952381179, graph 0 to 0.59406376952381179, graph 1 nohead dt 2 lw 1.5 lc rgb "#b2182b" front
set xlabel "η"
set ylabel "<M_{max}/M_{tot}>"
set key top right
set autoscale xfix
set offsets graph 0.03, graph 0.03, graph 0.25, 0   # margins; headroom for the key
set yrange [0:*]   # a non-negative quantity
set title "<M_{max}/M_{tot}> against η"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig04_order.svg"
plot \
  $d1 using 1:2:3 with yerrorlines lw 2 pt 7 ps 0.9 lc rgb "#2166ac" title "R = 15 cm", \
  NaN with lines dt 2 lw 1.5 lc rgb "#b2182b" title "η_c = 0.594 ± 0.026 (band: ± error)"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig04_order.png"
replot
set output
