#!/bin/sh
# make_case.sh DIR: writes an OpenFOAM (v1912) DPMFoam case, the peer of
# bench/scenes/bed_vs_dpmfoam.toml for bench/bed_vs_dpmfoam.sh: 20,000 glass beads of 2 mm
# (rho_p = 2442 kg/m^3) in water (rho 1000 kg/m^3, mu 1e-3 Pa s) in a square column of the 42.3 mm
# round column's area (37.5 mm side, 300 mm tall, 8 x 8 x 64 cells of 4.69 mm), fluidized from
# below at a superficial 0.05 m/s from t = 0, fluid step 1e-4 s fixed.
#
#   mesh      blockMesh; every patch is of type wall for the particles (pairCollision's
#             wallSpringSliderDashpot acts on wall patches): sides (noSlip for the fluid), bottom
#             (the fluid's inlet) and top (the fluid's pressure outlet), as in the Goldschmidt
#             tutorial.
#   inlet     interstitialInletVelocity with inletVelocity (0 0 U): the value given is the
#             superficial velocity, the patch velocity is U / alpha.water, so the flux into the
#             column is U A exactly whatever the beads next to the floor do.
#   pressure  p is kinematic (Pa / (kg/m^3)) and carries the hydrostatic part: DPMFoam's fluid
#             equation (UcEqn.H, v1912) is
#               d(alpha U)/dt + div(alpha phi U) - ... = -grad p + g + F_cloud / rho,
#             so at rest p_bottom - p_top = g H, and the bed's pressure drop is
#               dP = rho (p_bottom - p_top) - rho g H.
#             Two surfaceFieldValue function objects write the area averages of p on bottom and
#             top every step (postProcessing/pBottom, pTop).
#   beads     manualInjection at t = 0 of constant/kinematicCloudPositions: a cubic lattice of
#             PITCH (default 2.34375 mm = half a cell, 1.17 d), centred in the section, from the
#             floor up, the lowest COUNT (default 20,000) sites: 16 x 16 per layer, 78 full layers
#             and 32 beads in the 79th, the top one at 184 mm (solid fraction 0.325). The pitch is
#             commensurate with the 4.6875 mm cells on purpose: DPMFoam's void fraction is the
#             beads' volume in each cell (no smoothing), and at a pitch of 2.2 mm the cells held 8
#             to 27 beads, alpha.water fell to its floor in some, and the cloud blew up within
#             three steps (kinetic energy 0.05 J, bead speeds ~0.7 m/s); at half a cell every
#             cell holds 8. coflux's scene uses the same pitch inside its round column.
#             JITTER (default 0) moves each coordinate by a uniform random amount within
#             +-JITTER (up to 0.17 mm keeps the beads in their cells and apart). On the exact
#             lattice whole planes of beads fall through cell faces in the same step (t = 0.0276
#             s): the jump of alpha.water, the pressure equation's ddt(alpha) source, throws
#             p_bottom - p_top to +-1e6 Pa for ~25 steps. JITTER = 1.5e-4 spreads the crossings
#             over 0.022 to 0.034 s but the spikes stay (+-2e4 Pa): one 2 mm bead is 4 % of a
#             4.69 mm cell, and crossing a face in one 1e-4 s step it is a volume source some
#             40 times a cell's through-flow. This is DPMFoam's cell-wise void fraction at
#             2.3 bead diameters per cell, not a setting of this case.
#   forces    ErgunWenYuDrag (Ergun below alpha.water = 0.8, Wen-Yu above: coflux's "gidaspow")
#             and gravity, which in OpenFOAM's gravityForce is m g (1 - rho_f / rho_p): the beads
#             feel drag and buoyancy only, and the fluid -grad p not -alpha grad p, i.e. model B
#             as coflux's vans_model = "B"; no pressureGradient force. alphaMax 0.9 makes
#             alpha.water >= 0.1 (DPMFoam's alphacMin = 1 - alphaMax), coflux's dem.min_porosity.
#   contacts  pairCollision, pairSpringSliderDashpot and wallSpringSliderDashpot: Hertz (b = 1.5),
#             E = 1e6 Pa, nu = 0.25 for beads and walls, mu = 0.3, and the damping coefficient
#             alpha that gives e = 0.9 (see below); collisionResolutionSteps 12 (the tutorial's).
#             standardWallInteraction rebound (e 0.9, mu 0.3) only catches a parcel that would
#             cross a wall face.
#   output    fields and the cloud are written once, at endTime; the log has ExecutionTime and
#             ClockTime after every step (bench/bed_vs_dpmfoam.sh reads the timed window off it).
#
# The damping coefficient. OpenFOAM's pair and wall models (PairSpringSliderDashpot.C,
# WallSpringSliderDashpot.C) take
#   F_n = k_n delta^(3/2) - eta_n v_n,   k_n = 4/3 E* sqrt(R),   eta_n = alpha sqrt(M k_n) delta^(1/4)
# (R, M the reduced radius and mass; E* = E / (2 (1 - nu^2)) for two beads, and for a bead and a
# wall of the same material). Written in delta, M delta'' + alpha sqrt(M k_n) delta^(1/4) delta'
# + k_n delta^(3/2) = 0; scaling delta by the maximum Hertz overlap and t by the Hertz contact time
# leaves x'' + alpha x^(1/4) x' + x^(3/2) = 0: e depends on alpha only (Tsuji et al. 1992). The
# same damping written the LIGGGHTS way (coflux's hertz_mindlin, dem_node/solver/contact_models/),
#   eta_n = 2 sqrt(5/6) |beta| sqrt(2 E* sqrt(R delta) M),   beta = ln e / sqrt(ln^2 e + pi^2),
# is OpenFOAM's with alpha sqrt(4/3) = |beta| sqrt(20/3), that is
#   alpha = sqrt(5) |ln e| / sqrt(ln^2 e + pi^2)  = 0.07495 for e = 0.9;
# integrating x'' + alpha x^(1/4) x' + x^(3/2) = 0 from x = 0, x' = 1 (RK4, h = 1e-4) until x = 0
# again gives x' = -0.9000 at alpha = 0.07495, so the formula holds for OpenFOAM's force as written
# (no clipping of the tensile end of the contact, like OpenFOAM).
#
# Environment: COUNT (20000), PITCH (2.34375e-3 m), JITTER (0 m), U (0.05 m/s), END_TIME (0.04 s), DT (1e-4 s),
# RESTITUTION (0.9), YOUNGS (1e6 Pa), POISSON (0.25), FRICTION (0.3), CELLS_XY (8), CELLS_Z (64).
set -eu
dir=$1
count=${COUNT:-20000}
pitch=${PITCH:-2.34375e-3}
jitter=${JITTER:-0}
u=${U:-0.05}
end_time=${END_TIME:-0.04}
dt=${DT:-1e-4}
e=${RESTITUTION:-0.9}
youngs=${YOUNGS:-1e6}
poisson=${POISSON:-0.25}
mu=${FRICTION:-0.3}
nxy=${CELLS_XY:-8}
nz=${CELLS_Z:-64}
side=0.0375 height=0.3 d=0.002 rho_p=2442 rho_f=1000 nu=1e-6
alpha=$(awk -v e="$e" 'BEGIN { l = log(e); printf "%.6g", sqrt(5) * -l / sqrt(l * l + 3.14159265358979 ^ 2) }')
mkdir -p "$dir/system" "$dir/constant" "$dir/0"
. "$(dirname "$0")/../openfoam_header.sh"

header dictionary blockMeshDict > "$dir/system/blockMeshDict"
cat >> "$dir/system/blockMeshDict" <<H
convertToMeters 1;
vertices
(
    (0 0 0) ($side 0 0) ($side $side 0) (0 $side 0)
    (0 0 $height) ($side 0 $height) ($side $side $height) (0 $side $height)
);
blocks ( hex (0 1 2 3 4 5 6 7) ($nxy $nxy $nz) simpleGrading (1 1 1) );
boundary
(
    bottom { type wall; faces ((0 3 2 1)); }
    top    { type wall; faces ((4 5 6 7)); }
    walls  { type wall; faces ((0 1 5 4) (1 2 6 5) (2 3 7 6) (3 0 4 7)); }
);
H

header dictionary controlDict > "$dir/system/controlDict"
cat >> "$dir/system/controlDict" <<H
application DPMFoam;
startFrom startTime;
startTime 0;
stopAt endTime;
endTime $end_time;
deltaT $dt;
adjustTimeStep no;
writeControl runTime;
writeInterval $end_time;
purgeWrite 0;
writeFormat binary;
writePrecision 8;
writeCompression off;
timeFormat general;
timePrecision 8;
runTimeModifiable false;
functions
{
    pBottom
    {
        type surfaceFieldValue;
        libs ("libfieldFunctionObjects.so");
        writeControl timeStep;
        writeInterval 1;
        log false;
        writeFields false;
        regionType patch;
        name bottom;
        operation areaAverage;
        fields (p);
    }
    pTop
    {
        \$pBottom;
        name top;
    }
}
H

header dictionary fvSchemes > "$dir/system/fvSchemes"
cat >> "$dir/system/fvSchemes" <<'H'
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    default none;
    div(alphaPhi.water,U.water) Gauss linearUpwindV unlimited;
    div(((alpha.water*nuEff.water)*dev2(T(grad(U.water))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
H

header dictionary fvSolution > "$dir/system/fvSolution"
cat >> "$dir/system/fvSolution" <<'H'
solvers
{
    p { solver GAMG; tolerance 1e-8; relTol 0.01; smoother GaussSeidel; }
    pFinal { solver GAMG; tolerance 1e-8; relTol 0; smoother GaussSeidel; }
    U.water { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-7; relTol 0.1; }
    U.waterFinal { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-7; relTol 0; }
}
PIMPLE
{
    nOuterCorrectors 1;
    nCorrectors 2;
    momentumPredictor yes;
    nNonOrthogonalCorrectors 0;
    pRefCell 0;
    pRefValue 0;
}
relaxationFactors {}
H

header uniformDimensionedVectorField g > "$dir/constant/g"
echo "dimensions [0 1 -2 0 0 0 0]; value (0 0 -9.81);" >> "$dir/constant/g"
header dictionary transportProperties > "$dir/constant/transportProperties"
echo "continuousPhase water; rho.water $rho_f; transportModel Newtonian; nu $nu;" \
  >> "$dir/constant/transportProperties"
header dictionary turbulenceProperties.water > "$dir/constant/turbulenceProperties.water"
echo "simulationType laminar;" >> "$dir/constant/turbulenceProperties.water"

# The lattice: n x n sites per layer at the pitch, centred in the section, from the floor up.
header vectorField kinematicCloudPositions > "$dir/constant/kinematicCloudPositions"
awk -v count="$count" -v pitch="$pitch" -v side=$side -v d=$d -v jitter="$jitter" 'BEGIN {
  n = int((side - d) / pitch) + 1
  off = (side - (n - 1) * pitch) / 2
  if (off < d / 2 + jitter || 2 * jitter >= pitch - d) {
    print "make_case.sh: the lattice does not fit" > "/dev/stderr"; exit 1
  }
  srand(1)
  print "("
  for (k = 0; k < count; ++k) {
    i = k % n; j = int(k / n) % n; l = int(k / (n * n))
    printf "(%.6f %.6f %.6f)\n", off + i * pitch + jitter * (2 * rand() - 1),
      off + j * pitch + jitter * (2 * rand() - 1), off + l * pitch + jitter * (2 * rand() - 1)
  }
  print ")"
}' >> "$dir/constant/kinematicCloudPositions"

header dictionary kinematicCloudProperties > "$dir/constant/kinematicCloudProperties"
cat >> "$dir/constant/kinematicCloudProperties" <<H
solution
{
    active true;
    coupled true;
    transient yes;
    cellValueSourceCorrection off;
    maxCo 0.3;
    interpolationSchemes { rho.water cell; U.water cellPoint; mu.water cell; }
    integrationSchemes { U Euler; }
    sourceTerms { schemes { U semiImplicit 1; } }
}
constantProperties
{
    parcelTypeId 1;
    rhoMin 1e-15;
    minParcelMass 1e-15;
    rho0 $rho_p;
    youngsModulus $youngs;
    poissonsRatio $poisson;
    constantVolume false;
    alphaMax 0.9;
}
subModels
{
    particleForces
    {
        ErgunWenYuDrag { alphac alpha.water; }
        gravity;
    }
    injectionModels
    {
        model1
        {
            type manualInjection;
            massTotal 0;
            parcelBasisType fixed;
            nParticle 1;
            SOI 0;
            positionsFile "kinematicCloudPositions";
            U0 (0 0 0);
            sizeDistribution { type fixedValue; fixedValueDistribution { value $d; } }
        }
    }
    dispersionModel none;
    patchInteractionModel standardWallInteraction;
    standardWallInteractionCoeffs { type rebound; e $e; mu $mu; }
    heatTransferModel none;
    surfaceFilmModel none;
    collisionModel pairCollision;
    pairCollisionCoeffs
    {
        maxInteractionDistance $d;
        writeReferredParticleCloud no;
        pairModel pairSpringSliderDashpot;
        pairSpringSliderDashpotCoeffs
        {
            useEquivalentSize no;
            alpha $alpha;     // e = $e
            b 1.5;
            mu $mu;
            cohesionEnergyDensity 0;
            collisionResolutionSteps 12;
        }
        wallModel wallSpringSliderDashpot;
        wallSpringSliderDashpotCoeffs
        {
            useEquivalentSize no;
            collisionResolutionSteps 12;
            youngsModulus $youngs;
            poissonsRatio $poisson;
            alpha $alpha;
            b 1.5;
            mu $mu;
            cohesionEnergyDensity 0;
        }
        U U.water;
    }
    stochasticCollisionModel none;
    radiation off;
}
cloudFunctions {}
H

header volVectorField U.water > "$dir/0/U.water"
cat >> "$dir/0/U.water" <<H
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{
    walls  { type noSlip; }
    bottom
    {
        type interstitialInletVelocity;   // inletVelocity is superficial: U = it / alpha
        inletVelocity uniform (0 0 $u);
        value uniform (0 0 $u);
        phi phi.water;
        alpha alpha.water;
    }
    top
    {
        type pressureInletOutletVelocity;
        phi phi.water;
        inletValue uniform (0 0 0);
        value uniform (0 0 0);
    }
}
H
header volScalarField p > "$dir/0/p"
cat >> "$dir/0/p" <<'H'
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    walls  { type fixedFluxPressure; value uniform 0; }
    bottom { type fixedFluxPressure; value uniform 0; }
    top    { type fixedValue; value uniform 0; }
}
H
echo "make_case.sh: $dir: $count beads at pitch $pitch m, U = $u m/s, alpha = $alpha (e = $e), endTime $end_time s" >&2
