#!/bin/sh
# make_case.sh DIR RE VARIANT: writes an OpenFOAM (v1912) case for a fixed sphere of d = 1 mm in
# water (nu = 1e-6 m^2/s) at Reynolds number RE, in a box 24 d wide centred on the sphere, flow
# along +z, body-fitted by snappyHexMesh around a searchableSphere:
#   moderate  ~8 cells per diameter on the surface (background cells of d, surface level 3)
#   fine      ~16 cells per diameter (surface level 4)
# both with three prism layers on the sphere, refinement shells around it and a wake box behind
# it; laminar steady simpleFoam (SIMPLEC) until the initial residuals of U and p fall below 1e-5;
# forceCoeffs reports C_D on the reference area pi d^2 / 4 and the inflow speed.
set -eu
dir=$1 re=$2 variant=$3
d=0.001
nu=1e-6
u=$(awk -v re="$re" -v d=$d -v nu=$nu 'BEGIN { printf "%.10g", re * nu / d }')
case $variant in
  moderate) level=3 ;;
  fine) level=4 ;;
  *) echo "make_case.sh: variant must be moderate or fine, got '$variant'" >&2; exit 2 ;;
esac
shell=$((level - 1))
wake=$((level - 1))
mkdir -p "$dir/system" "$dir/constant" "$dir/0"
. "$(dirname "$0")/../openfoam_header.sh"

header dictionary blockMeshDict > "$dir/system/blockMeshDict"
cat >> "$dir/system/blockMeshDict" <<H
convertToMeters 0.001;   // lengths in mm = d
vertices
(
    (-12 -12 -12) (12 -12 -12) (12 12 -12) (-12 12 -12)
    (-12 -12 12) (12 -12 12) (12 12 12) (-12 12 12)
);
blocks ( hex (0 1 2 3 4 5 6 7) (24 24 24) simpleGrading (1 1 1) );
boundary
(
    inlet  { type patch; faces ((0 3 2 1)); }
    outlet { type patch; faces ((4 5 6 7)); }
    sides  { type patch; faces ((0 1 5 4) (1 2 6 5) (2 3 7 6) (3 0 4 7)); }
);
H

header dictionary snappyHexMeshDict > "$dir/system/snappyHexMeshDict"
cat >> "$dir/system/snappyHexMeshDict" <<H
castellatedMesh true;
snap true;
addLayers true;
geometry
{
    sphere { type searchableSphere; centre (0 0 0); radius 0.0005; }
    shell  { type searchableSphere; centre (0 0 0); radius 0.0015; }
    wake   { type searchableBox; min (-0.0015 -0.0015 0); max (0.0015 0.0015 0.006); }
}
castellatedMeshControls
{
    maxLocalCells 4000000;
    maxGlobalCells 8000000;
    minRefinementCells 0;
    nCellsBetweenLevels 3;
    features ();
    refinementSurfaces { sphere { level ($level $level); patchInfo { type wall; } } }
    resolveFeatureAngle 30;
    refinementRegions
    {
        shell { mode inside; levels ((1e15 $shell)); }
        wake  { mode inside; levels ((1e15 $wake)); }
    }
    locationInMesh (0.0071 0.0063 -0.0082);
    allowFreeStandingZoneFaces true;
}
snapControls
{
    nSmoothPatch 3;
    tolerance 2.0;
    nSolveIter 100;
    nRelaxIter 5;
    nFeatureSnapIter 10;
}
addLayersControls
{
    relativeSizes true;
    layers { sphere { nSurfaceLayers 3; } }
    expansionRatio 1.2;
    finalLayerThickness 0.5;
    minThickness 0.1;
    nGrow 0;
    featureAngle 130;
    nRelaxIter 5;
    nSmoothSurfaceNormals 1;
    nSmoothNormals 3;
    nSmoothThickness 10;
    maxFaceThicknessRatio 0.5;
    maxThicknessToMedialRatio 0.3;
    minMedialAxisAngle 90;
    nBufferCellsNoExtrude 0;
    nLayerIter 50;
}
meshQualityControls
{
    maxNonOrtho 65;
    maxBoundarySkewness 20;
    maxInternalSkewness 4;
    maxConcave 80;
    minVol 1e-30;
    minTetQuality 1e-30;
    minArea -1;
    minTwist 0.02;
    minDeterminant 0.001;
    minFaceWeight 0.05;
    minVolRatio 0.01;
    minTriangleTwist -1;
    nSmoothScale 4;
    errorReduction 0.75;
}
mergeTolerance 1e-6;
H

header dictionary controlDict > "$dir/system/controlDict"
cat >> "$dir/system/controlDict" <<H
application simpleFoam;
startFrom latestTime;
startTime 0;
stopAt endTime;
endTime 5000;
deltaT 1;
writeControl timeStep;
writeInterval 5000;
purgeWrite 1;
writeFormat binary;
writePrecision 8;
runTimeModifiable false;
functions
{
    forceCoeffs1
    {
        type forceCoeffs;
        libs ("libforces.so");
        writeControl timeStep;
        writeInterval 1;
        patches (sphere);
        rho rhoInf;
        rhoInf 1;
        liftDir (1 0 0);
        dragDir (0 0 1);
        CofR (0 0 0);
        pitchAxis (0 1 0);
        magUInf $u;
        lRef $d;
        Aref $(awk -v d=$d 'BEGIN { printf "%.10g", 3.14159265358979 * d * d / 4 }');
    }
}
H

header dictionary fvSchemes > "$dir/system/fvSchemes"
cat >> "$dir/system/fvSchemes" <<'H'
ddtSchemes { default steadyState; }
gradSchemes { default Gauss linear; grad(U) cellLimited Gauss linear 1; }
divSchemes
{
    default none;
    div(phi,U) bounded Gauss linearUpwind grad(U);
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear limited corrected 0.5; }
interpolationSchemes { default linear; }
snGradSchemes { default limited corrected 0.5; }
wallDist { method meshWave; }
H

header dictionary fvSolution > "$dir/system/fvSolution"
cat >> "$dir/system/fvSolution" <<'H'
solvers
{
    p { solver GAMG; smoother GaussSeidel; tolerance 1e-8; relTol 0.05; }
    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-9; relTol 0.1; }
}
SIMPLE
{
    consistent yes;
    nNonOrthogonalCorrectors 1;
    residualControl { p 1e-5; U 1e-5; }
}
relaxationFactors { equations { U 0.9; } fields { p 1; } }
H

header dictionary decomposeParDict > "$dir/system/decomposeParDict"
echo "numberOfSubdomains 2; method scotch;" >> "$dir/system/decomposeParDict"

header dictionary transportProperties > "$dir/constant/transportProperties"
echo "transportModel Newtonian; nu $nu;" >> "$dir/constant/transportProperties"
header dictionary turbulenceProperties > "$dir/constant/turbulenceProperties"
echo "simulationType laminar;" >> "$dir/constant/turbulenceProperties"

header volVectorField U > "$dir/0/U"
cat >> "$dir/0/U" <<H
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 $u);
boundaryField
{
    inlet  { type fixedValue; value uniform (0 0 $u); }
    outlet { type inletOutlet; inletValue uniform (0 0 0); value uniform (0 0 $u); }
    sides  { type slip; }
    sphere { type noSlip; }
}
H
header volScalarField p > "$dir/0/p"
cat >> "$dir/0/p" <<'H'
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    inlet  { type zeroGradient; }
    outlet { type fixedValue; value uniform 0; }
    sides  { type slip; }
    sphere { type zeroGradient; }
}
H
