# A 20 x 10 map of 0.5 m cells for the grstapse import tests. grstapse reads
# only image, resolution and the origin's x and y: negate and the thresholds
# below would invert the map for map_server, and are not read.
image: wall.pgm
resolution: 0.5
origin: [-1.0, -2.0, 0.0]
negate: 1
occupied_thresh: 0.65
free_thresh: 0.196
