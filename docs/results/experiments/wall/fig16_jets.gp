# Figure 16 of the fragsim study report: fig16_jets
# Written by fragsim's report generator. Re-plot with: gnuplot fig16_jets.gp
# (run in this folder; writes fig16_jets.svg and fig16_jets.png)
# Data: data/fig16_jets.csv (columns: 1=R 2=eta 3=mean 4=se 5=jet_mass 6=jet_mass_se 7=jet_fragments)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig16_jets.csv" using 2:3:4:1 with table if (abs($1 - (15)) <= 1e-9 * abs(15) + 1e-300)
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
set object 1 rect from 0.69750803800373085, graph 0 to 0.75239657094426038, graph 1 behind fillcolor rgb "#f4a582" fillstyle solid 0.30 noborder
set arrow 1 from 0.72495230447399561, graph 0 to 0.72495230447399561, graph 1 nohead dt 2 lw 1.5 lc rgb "#b2182b" front
set xlabel "η"
set ylabel "jet kinetic energy / E_0"
set key top right
set autoscale xfix
set offsets graph 0.03, graph 0.03, graph 0.3, 0   # margins; headroom for the key
set yrange [0:*]   # a non-negative quantity
set title "jet kinetic energy / E_0 against η for every R"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig16_jets.svg"
plot \
  $d1 using 1:2:3 with yerrorlines lw 2 pt 7 ps 0.8 lc rgb "#440154" title "R = 15 cm", \
  NaN with lines dt 2 lw 1.5 lc rgb "#b2182b" title "η_c = 0.725 ± 0.027 (band: ± error)"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig16_jets.png"
replot
set output
