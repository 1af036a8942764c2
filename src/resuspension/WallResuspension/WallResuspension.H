/*---------------------------------------------------------------------------*\
Class
    Foam::WallResuspension

Group
    ResusFoam cloud function objects

Description
    Stochastic release of deposited parcels by the local wall shear of the
    flow: the Kinetic Monte Carlo rolling rate of the review (eq. 6), or the
    sliding / pull-off / summed rates, for every deposited (inactive) parcel
    at its wall face, every cloud step.

    Release rule (exact by construction, one random number per lifetime).
    Each deposited parcel carries a hazard budget E = -ln(xi), xi drawn once
    from its identity (origProc, origId). Every step its integrated hazard
    H grows by r dt, r the rate at the end-of-step wall shear; the parcel
    leaves in the step where H reaches E. The survival probability after n
    steps is exp(-sum r dt), the same law as a release with probability
    1 - exp(-r dt) per step, with no random draw per step. When 'all'
    mechanisms act, the one that fired is drawn at release (probability
    r_m/sum r) from the identity and the time index.

    Storage of the hazard: a per-parcel lagrangian field
    <time>/lagrangian/<cloud>/resuspensionHazard (scalarField, written in
    binary at full precision at write times, aligned with the cloud's
    parcels). decomposePar, reconstructPar and a restart carry it with the
    parcels, exactly, whatever the decomposition; the budget itself is never
    stored since it is a function of the identity.

    Per step, work is split by what it depends on:
      - per deposit face: u* = sqrt(|nuEff snGrad(U)_t|), the drag and lift
        scales (dragPerRadiusSquared, liftScale) and k dt;
      - per deposited parcel, cached in a structure of arrays when the parcel
        is deposited: the face, the resisting moment, the drag and lift arms
        (geometry and the quenched aerodynamic factor), the budget, the
        hazard, the mass; the per-step work is D = a Fd' + b FL',
        H += k dt shape(R/D) (one exp; the annealed average is tabulated in
        ln(R/D) as resusfoam.zerod does).
    Released parcels are removed and counted (releaseMode remove: the 0D
    model's no-re-deposition assumption) or rejoin the flow (reentrain): set
    active with the carrier velocity of their cell, moved off the wall to one
    radius from the face, and marked with resuspension::releasedTypeId (the
    wallDeposition patch interaction model does not deposit them again
    unless redeposit). The deposit is held out of the cloud while the cloud
    moves (deposited parcels do not move), and between steps for one-way
    coupled clouds: it is back in the cloud at write times (a host that
    writes the time before evolving the cloud has the cloud's files of that
    time written again with it) and every step for two-way coupled clouds,
    whose coupling fields are computed from the parcels.

    Optionally a monolayer of nParcels parcels is laid at the first step,
    uniformly by area over a wall patch (or the part of it whose face centres
    lie in a box), one radius off the wall (or half the wall cell's centre
    distance if that is smaller), as in wind-tunnel experiments. Positions
    depend on the seed and parcel index only (not on the decomposition); the
    monolayer parcels get origProc -1, origId = index.

    Restart: the counters and the number of parcels still deposited are kept
    in the cloud's output properties. A restart whose parcels do not agree
    with them (output properties or lagrangian files missing or truncated)
    stops with a FatalError naming the file: the deposit is never laid again
    over survivors, and never silently lost.

    Outputs: postProcessing/lagrangian/<cloud>/<name>/<startTime>/<patch>.dat
    (time, area-mean u* over the deposit region, deposited, released,
    remaining, fraction remaining, released per mechanism, deposited mass,
    mean u* over the parcels still deposited), optionally the u* of every
    deposit face at an interval (<patch>_faces.dat: face centre, area and
    deposited parcels at the start; <patch>_uTau.dat: time and u* per face
    in that order), surface fields at write times (deposited number and
    mass per area, expected release rate per area, u*), one log line per
    step.

Usage
    \verbatim
    cloudFunctions
    {
        resuspension
        {
            type            wallResuspension;
            patches         (lowerWall);   // wall patches holding deposits
            releaseMode     remove;        // remove | reentrain
            maxReleaseProbability 0.2;     // warn above this 1-exp(-r dt)
            faceHistoryInterval 0;         // [s] > 0: write u* per face
            // resuspensionCoeffs.H: contactRadius, jkrForce, roughnessFactor,
            // adhesionSpread, mechanism, frictionCoefficient, lift,
            // frequencyModel, frequency, aeroNoise, aeroCv, seed
            monolayer                      // optional
            {
                patch       lowerWall;
                nParcels    10000;         // whole number > 0
                diameter    72e-6;         // [m] > 0
                nParticle   1;             // particles per parcel, > 0
                box         ((0 -1 -1) (0.1 1 1));  // optional [m]
            }
        }
    }
    \endverbatim

SourceFiles
    WallResuspension.C

\*---------------------------------------------------------------------------*/

#ifndef WallResuspension_H
#define WallResuspension_H

#include "CloudFunctionObject.H"
#include "resuspensionCoeffs.H"
#include "releasedParcelMarker.H"
#include "boundBox.H"
#include "OFstream.H"
#include "volFields.H"
#include <cstdint>
#include <limits>

namespace Foam
{

template<class CloudType>
class WallResuspension
:
    public CloudFunctionObject<CloudType>
{
public:

    //- What happens to a released parcel
    enum class releaseModeType { remove, reentrain };
    static const Enum<releaseModeType> releaseModeTypeNames;

private:

    typedef typename CloudType::parcelType parcelType;

    //- Names of the per-parcel fields (hazard; OU state of lognormal noise)
    static const word hazardFieldName;
    static const word noiseFieldName;

    // Coefficients (read once)

        resuspension::resuspensionCoeffs coeffs_;
        labelList patchIDs_;
        releaseModeType releaseMode_;
        scalar maxReleaseProbability_;
        //- r dt above which the release probability exceeds it
        scalar maxHazardStep_;
        //- Interval of the per-face u* history [s] (0: none)
        scalar faceHistoryInterval_;
        //- Number of mechanisms evaluated (1, or 3 for 'all')
        label nMech_;
        //- The mechanisms evaluated
        FixedList<resuspension::mechanismType, 3> mech_;
        //- r/k as a function of R/D (plain or annealed)
        resuspension::rateShape shape_;

        // Monolayer
        bool monolayer_;
        label monolayerPatch_;
        label monolayerN_;
        scalar monolayerDiameter_;
        scalar monolayerNParticle_;
        bool monolayerHasBox_;
        boundBox monolayerBox_;
        bool monolayerCreated_;

    // Geometry (built once)

        //- For each cell: its deposit faces, as indices into the face arrays
        labelListList cellDepositFaces_;

        //- First entry of each deposit patch in the face arrays (size + 1)
        labelList faceStart_;

        //- Per face (all deposit patches): in the deposit region (box or all)
        boolList inRegion_;

        //- Per face: area [m2], centre [m], unit normal (out of the domain),
        //  wall cell, mesh face index
        scalarField faceArea_;
        vectorField faceCentre_;
        vectorField faceNormal_;
        labelList faceCell_;
        labelList meshFace_;

        //- Per face: parcels deposited on it now, and their mass [kg]
        labelList faceCount_;
        scalarField faceMass_;

    // Face state, per deposit face, every step

        scalarField uTau_;          // friction velocity [m/s]
        scalarField dragScale_;     // Fd/Rp^2 [N/m2]
        scalarField liftScale_;     // FL/Rp^n [N/m^n]
        scalarField hazardRate_;    // k [1/s]

    // The deposit: structure of arrays, one entry per deposited parcel

        DynamicList<parcelType*> parcel_;
        DynamicList<label> face_;
        //- nMech_ entries per parcel: resisting R, drag arm a, lift arm b
        DynamicList<scalar> resisting_;
        DynamicList<scalar> dragArm_;
        DynamicList<scalar> liftArm_;
        DynamicList<label> origProc_;   // identity of the parcel
        DynamicList<label> origId_;
        //- Lognormal noise only: the OU state Y [-] and the factor X [-]
        DynamicList<scalar> noiseY_;
        DynamicList<scalar> noiseX_;
        DynamicList<scalar> budget_;    // E = -ln xi [-]
        DynamicList<scalar> hazard_;    // integral of r dt so far [-]
        DynamicList<scalar> mass_;      // nParticle x parcel mass [kg]

        //- Whether the deposit is out of the cloud (during the cloud's motion,
        //  and between steps but at write times for one-way clouds)
        bool held_;

        //- Whether the deposit has been read (first preEvolve)
        bool loaded_;

        //- The time the cloud's parcels were read from
        word startTimeName_;

    // State (per deposit patch, global, persisted)

        List<FixedList<label, 3>> released_;
        scalarList releasedMass_;

    // Per step (global, after reduction)

        labelList remaining_;
        scalarList remainingMass_;
        scalarList sumUTauDeposit_;
        scalarList uTauMean_;       // area mean over the deposit region

        //- Counters as of the write time's parcels, for hosts that evolve
        //  the cloud after writing (then written in preEvolve)
        bool writtenBeforeEvolve_;

        //- Wall time of this step's model work [s]
        double modelTime_;

    // Output

        PtrList<OFstream> files_;
        PtrList<OFstream> historyFiles_;
        //- Per deposit patch (master): the faces gathered from every
        //  processor in canonical order (by centre)
        List<labelList> historyOrder_;
        scalar lastHistoryTime_;


    // Private Member Functions

        // Set-up

            void readControls(const resuspension::checkedDictionary& cd);
            void readMonolayer(const resuspension::checkedDictionary& cd);
            void buildGeometry();
            //- First step: interaction model, parcel size, restart state
            void checkSetUp() const;
            void createMonolayer();
            //- First step: the deposit read from the start time, checked
            //  against the output properties, its hazard read
            void loadDeposit();

        // Deposit

            //- Deposit face (index into the face arrays) of parcel p, or -1
            label depositFace(const parcelType& p) const;
            //- Append a deposited parcel with hazard H (and OU state Y of
            //  the lognormal noise, drawn from its identity when not given)
            void append
            (
                parcelType& p, label face, scalar hazard,
                scalar noiseY = std::numeric_limits<scalar>::quiet_NaN()
            );
            //- Lognormal noise: advance every parcel's Y over the step
            void advanceNoise(scalar dt);
            //- Move the new inactive parcels of the cloud into the arrays;
            //  returns the number of inactive parcels away from deposit walls
            label collectNewDeposit();
            void holdDeposit();
            void returnDeposit();

        // Steps

            //- u*, drag and lift scales and k per deposit face
            void updateFaceState();
            //- Hazard of every deposited parcel; the released ones (indices,
            //  mechanism) are returned and removed from the arrays
            void release
            (
                DynamicList<parcelType*>& releasedParcels,
                DynamicList<label>& releasedFace,
                DynamicList<label>& releasedMechanism,
                label& nBiased,
                scalar& maxHazardStep
            );
            //- H += r dt for every single-mechanism parcel, D = driving(i, f)
            template<class DrivingForce>
            void integrateHazard
            (
                const DrivingForce& driving,
                scalar dt,
                DynamicList<label>& gone,
                label& nBiased,
                scalar& maxHazardStep
            );
            void reentrain(parcelType& p, label face);
            //- Global counters of this step
            void reduceCounters
            (
                const labelList& releasedFace,
                const labelList& releasedMechanism,
                const scalarList& releasedMass
            );
            void writeSeries();
            void writeFaceHistory();

        // Write

            //- Per-parcel fields aligned with the cloud's parcels
            void writeHazard() const;
            void writeParcelField
            (
                const word& name, const UList<scalar>& values
            ) const;
            //- Counters and deposit into the output properties
            void writeProperties();
            void writeFields() const;

        //- Rate of mechanism slot m of parcel i at its face [1/s]
        inline scalar rate(label i, label m) const
        {
            const label f = face_[i];
            const label j = i*nMech_ + m;
            const scalar D =
                (dragArm_[j]*dragScale_[f] + liftArm_[j]*liftScale_[f])
               *(noiseX_.size() ? noiseX_[i] : scalar(1));
            return D > 0 ? hazardRate_[f]*shape_(resisting_[j]/D) : 0;
        }

        //- Slot (deposit patch) of face f
        label slotOf(label f) const;

        //- The cloud's output properties file (for messages)
        fileName outputPropertiesPath() const;

        //- Global number of parcels deposited per deposit patch
        labelList countDeposit() const;


protected:

    virtual void write();


public:

    TypeName("wallResuspension");

    WallResuspension
    (
        const dictionary& dict,
        CloudType& owner,
        const word& modelName
    );

    WallResuspension(const WallResuspension<CloudType>& wr);

    virtual autoPtr<CloudFunctionObject<CloudType>> clone() const
    {
        return autoPtr<CloudFunctionObject<CloudType>>
        (
            new WallResuspension<CloudType>(*this)
        );
    }

    virtual ~WallResuspension();

    virtual void preEvolve();
    virtual void postEvolve();
};

} // End namespace Foam

#ifdef NoRepository
    #include "WallResuspension.C"
#endif

#endif
