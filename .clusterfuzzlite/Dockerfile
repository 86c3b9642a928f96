# ClusterFuzzLite / OSS-Fuzz build image for rayproof's cargo-fuzz targets.
FROM gcr.io/oss-fuzz-base/base-builder-rust
# rug builds GMP from source, which needs m4.
RUN apt-get update && apt-get install -y m4 zip
COPY . $SRC/rayproof
WORKDIR $SRC/rayproof
COPY .clusterfuzzlite/build.sh $SRC/
